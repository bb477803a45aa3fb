#pragma once
// Damped Newton on f(x) = 0 with the model's analytic Jacobian.
#include <string>

#include "stsp/model/model.hpp"

namespace stsp {

struct NewtonOptions {
  double ftol = 1e-9;   // max-norm of f accepted at convergence
  double xtol = 1e-11;  // relative max-norm of the last Newton step
  int max_iterations = 60;
  void validate() const;  // throws InputError naming the bad option
};

struct NewtonResult {
  bool converged = false;
  Vec x;
  double residual = 0;  // max-norm of f(x)
  int iterations = 0;
  std::string reason;   // why it failed (empty when converged)
};

// Backtracking on |f|, the full step always tried first (so the last
// iterations are pure Newton). Never throws on a singular Jacobian or a
// non-finite value: it reports them in `reason`.
NewtonResult newton_equilibrium(const Model& m, ConstVecRef x0, const NewtonOptions& opts = {});

}  // namespace stsp
