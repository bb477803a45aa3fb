#pragma once
// Floquet multipliers of a periodic orbit, from its monodromy matrix or, to
// resolve every multiplier, from the monodromy's factors by a periodic QR.
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "stsp/core/stability.hpp"
#include "stsp/orbit/periodic_qr.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct FloquetResult {
  Eigen::VectorXcd multipliers;     // sorted by decreasing modulus
  Vec modulus, argument, exponents; // |mu|, arg mu, ln|mu| / T, in the same order
  // "periodic QR" (multipliers from the factors) or "monodromy eigenvalues".
  std::string method;
  PeriodicEigenvalues periodic;     // with method "periodic QR"
  // The same multipliers from the eigenvalues of the formed monodromy, and
  // the largest |mu_periodic - mu_monodromy| over multipliers with |mu| >=
  // 1e-6: two methods agreeing where both resolve them (NaN without factors).
  Eigen::VectorXcd monodromy_multipliers;
  double method_agreement = NAN;
  int trivial = -1;                 // index of the trivial multiplier
  double trivial_distance = 0;      // |mu_trivial - 1|: the accuracy check
  double trivial_alignment = 0;     // |cos| of its eigenvector with f(x_0)
  double flow_invariance = 0;       // |M f(x0) - f(x0)| / |f(x0)|, another check
  // method "Arnoldi" (krylov_shooting.hpp): only the leading multipliers, the
  // largest residual |M y - mu y| of their Ritz pairs, and the products used.
  double ritz_residual = NAN;
  long products = 0;
  int leading = -1;                 // largest nontrivial multiplier (-1 if dim 1)
  std::string leading_kind;         // "real positive", "real negative", "complex pair"
  Stability stability = Stability::Marginal;
};

// marginal_band: nontrivial multipliers with ||mu| - 1| below it are marginal.
// From the formed monodromy: multipliers below ~1e-16 |mu_max| are round-off.
FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period, const Mat& monodromy,
                               double marginal_band = 1e-6);
// From the factors (ShootingResult::monodromy_factors): every multiplier
// resolved, with the monodromy eigenvalues kept for comparison. When
// periodic.converged is false (a block larger than 2 x 2 remained, e.g. three
// multipliers of one modulus), that block's multipliers are only as good as
// the monodromy's.
FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period,
                               const std::vector<Mat>& monodromy_factors,
                               double marginal_band = 1e-6);
// An orbit with the spatio-temporal symmetry x(t + T/k) = S x(t) (S a
// permutation): its monodromy is R^k for the reduced map R = S^-1 Φ_{T/k},
// so the multipliers are the k-th powers of R's eigenvalues. reduced_factors
// are R's factors (the segment's, then S^-1).
FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period,
                               const std::vector<Mat>& reduced_factors, int k,
                               double marginal_band = 1e-6);

}  // namespace stsp
