#pragma once
// One equilibrium refined by Newton, with its spectrum, stability and symmetry.
#include <string>

#include "stsp/core/stability.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct EquilibriumResult {
  bool converged = false;
  std::string message;
  Vec x;
  double residual = 0;              // |f(x)|_inf
  Eigen::VectorXcd eigenvalues;     // of the Jacobian, sorted by decreasing real part
  Stability stability = Stability::Marginal;
  std::string symmetry;             // permutations fixing x: "(2 3)", "synchronous S3", "none"
  int iterations = 0;
};

// Damped Newton on f(x) = 0 (newton_equilibrium of stsp/equilibria.hpp), its
// spectrum and symmetry.
EquilibriumResult refine_equilibrium(const Model& m, ConstVecRef guess, double tolerance = 1e-10,
                                     int max_iterations = 50);

}  // namespace stsp
