// Floquet multipliers of a periodic orbit and the linearisation of an
// equilibrium.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/equilibria.hpp"
#include "stsp/error.hpp"
#include "stsp/orbit.hpp"
#include "orbit_internal.hpp"

namespace stsp {

std::string stability_name(Stability s) {
  switch (s) {
    case Stability::Stable: return "stable";
    case Stability::Unstable: return "unstable";
    case Stability::Marginal: return "marginal";
  }
  return "?";
}

FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period, const Mat& M,
                               double marginal_band) {
  const int n = m.dim();
  if (M.rows() != n || M.cols() != n)
    throw InputError(fmt::format("monodromy must be {} x {}", n, n));
  if (!M.allFinite()) throw NumericalError("monodromy matrix is not finite");
  Eigen::EigenSolver<Mat> es(M, true);
  if (es.info() != Eigen::Success) throw NumericalError("eigenvalues of the monodromy failed");
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  const Eigen::VectorXcd ev = es.eigenvalues();
  // Ties in modulus (conjugate pairs) are ordered by the imaginary part so the
  // order does not depend on the eigen-solver's.
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    const double ma = std::abs(ev[a]), mb = std::abs(ev[b]);
    if (ma != mb) return ma > mb;
    return ev[a].imag() > ev[b].imag();
  });
  FloquetResult r;
  r.multipliers.resize(n);
  r.modulus.resize(n);
  r.argument.resize(n);
  r.exponents.resize(n);
  Vec f(n);
  m.rhs(0.0, x0, f);
  const double fnorm = f.norm();
  r.flow_invariance = fnorm > 0 ? (M * f - f).norm() / fnorm : INFINITY;
  Eigen::MatrixXcd vecs(n, n);
  for (int k = 0; k < n; ++k) {
    const int i = idx[k];
    r.multipliers[k] = ev[i];
    r.modulus[k] = std::abs(ev[i]);
    r.argument[k] = std::arg(ev[i]);
    r.exponents[k] = std::log(r.modulus[k]) / period;
    vecs.col(k) = es.eigenvectors().col(i);
  }
  // The trivial multiplier belongs to the eigenvector along the flow. It is
  // picked as the multiplier closest to 1; its alignment with f is reported
  // so that a wrong pick (another multiplier near 1) is visible.
  double best = INFINITY;
  for (int k = 0; k < n; ++k) {
    const double d = std::abs(r.multipliers[k] - 1.0);
    if (d < best) {
      best = d;
      r.trivial = k;
    }
  }
  r.trivial_distance = best;
  if (fnorm > 0) {
    const Eigen::VectorXcd v = vecs.col(r.trivial);
    r.trivial_alignment = std::abs(v.dot(f.cast<std::complex<double>>())) / (v.norm() * fnorm);
  }
  bool any_unstable = false, any_marginal = false;
  for (int k = 0; k < n; ++k) {
    if (k == r.trivial) continue;
    if (r.leading < 0) r.leading = k;
    if (r.modulus[k] > 1.0 + marginal_band) any_unstable = true;
    else if (r.modulus[k] >= 1.0 - marginal_band) any_marginal = true;
  }
  r.stability = any_unstable   ? Stability::Unstable
                : any_marginal ? Stability::Marginal
                               : Stability::Stable;
  if (r.leading >= 0) {
    const auto mu = r.multipliers[r.leading];
    if (std::abs(mu.imag()) > 1e-12 * std::max(1.0, std::abs(mu)))
      r.leading_kind = "complex pair";
    else
      r.leading_kind = mu.real() >= 0 ? "real positive" : "real negative";
  }
  return r;
}

EquilibriumResult refine_equilibrium(const Model& m, ConstVecRef guess, double tol, int max_it) {
  m.check_state(guess, "equilibrium guess");
  // The Newton iteration and the spectrum are the equilibria module's; this
  // adds the verdict in the orbit module's terms and the symmetry.
  NewtonOptions no;
  no.ftol = tol * (1.0 + guess.lpNorm<Eigen::Infinity>());
  no.max_iterations = max_it;
  const NewtonResult nr = newton_equilibrium(m, guess, no);
  EquilibriumResult r;
  r.x = nr.x;
  r.residual = nr.residual;
  r.iterations = nr.iterations;
  r.converged = nr.converged;
  if (!r.converged) {
    r.message = nr.reason.empty() ? "Newton did not converge" : nr.reason;
    return r;
  }
  r.message = "converged";
  Mat J(m.dim(), m.dim());
  m.jacobian(0.0, r.x, J);
  const Spectrum sp = analyse_spectrum(J);
  r.eigenvalues = sp.eigenvalues;
  r.stability = sp.stability == "stable"     ? Stability::Stable
                : sp.stability == "unstable" ? Stability::Unstable
                                             : Stability::Marginal;
  const auto perms = detail::unit_permutations(m);
  std::vector<SymmetryElement> kept;
  for (std::size_t k = 1; k < perms.size(); ++k) {
    const double d = ((detail::permuted(m, perms[k], r.x) - r.x).array().abs() /
                      (1.0 + r.x.array().abs())).maxCoeff();
    if (d <= 1e-8) kept.push_back({perms[k], 0, 1, d});
  }
  r.symmetry = m.units() > 0 && perms.size() > 1
                   ? detail::symmetry_summary(kept, m.units(), static_cast<int>(perms.size()) - 1,
                                              false)
                   : "n/a";
  return r;
}

}  // namespace stsp
