// Damped Newton on f(x) = 0.
#include "stsp/equilibria/newton.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp {

void NewtonOptions::validate() const {
  if (!(ftol > 0) || !std::isfinite(ftol))
    throw InputError(fmt::format("Newton ftol = {} must be a positive number", ftol));
  if (!(xtol > 0) || !std::isfinite(xtol))
    throw InputError(fmt::format("Newton xtol = {} must be a positive number", xtol));
  if (max_iterations < 1)
    throw InputError(fmt::format("Newton max_iterations = {} must be >= 1", max_iterations));
}

NewtonResult newton_equilibrium(const Model& m, ConstVecRef x0, const NewtonOptions& o) {
  const int n = m.dim();
  NewtonResult r;
  r.x = x0;
  Vec f(n), ftrial(n), xtrial(n), dx(n);
  Mat J(n, n);
  m.rhs(0.0, r.x, f);
  if (!f.allFinite()) {
    r.reason = "f is not finite at the start";
    r.residual = INFINITY;
    return r;
  }
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    r.residual = f.lpNorm<Eigen::Infinity>();
    m.jacobian(0.0, r.x, J);
    Eigen::FullPivLU<Mat> lu(J);
    if (lu.rank() < n) {
      r.reason = fmt::format("singular Jacobian (rank {} of {})", lu.rank(), n);
      return r;
    }
    dx = lu.solve(-f);
    // Backtracking keeps far seeds from being thrown out of the region where
    // the sigmoid is informative; the full step is always tried first so the
    // final iterations are pure Newton (quadratic).
    const double f0 = f.norm();
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      xtrial = r.x + alpha * dx;
      m.rhs(0.0, xtrial, ftrial);
      if (ftrial.allFinite() && ftrial.norm() <= (1.0 - 1e-4 * alpha) * f0) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Already at the accuracy floor: the step is below rounding.
      if (r.residual <= o.ftol) {
        r.converged = true;
        return r;
      }
      r.reason = fmt::format("line search failed at |f| = {:.3g}", r.residual);
      return r;
    }
    r.x = xtrial;
    f = ftrial;
    const double step = alpha * dx.lpNorm<Eigen::Infinity>();
    if (alpha == 1.0 && step <= o.xtol * (1.0 + r.x.lpNorm<Eigen::Infinity>()) &&
        f.lpNorm<Eigen::Infinity>() <= o.ftol) {
      r.residual = f.lpNorm<Eigen::Infinity>();
      r.converged = true;
      ++r.iterations;
      return r;
    }
  }
  r.residual = f.lpNorm<Eigen::Infinity>();
  if (r.residual <= o.ftol) {
    r.converged = true;
    return r;
  }
  r.reason = fmt::format("no convergence in {} iterations (|f| = {:.3g})", o.max_iterations,
                         r.residual);
  return r;
}

}  // namespace stsp
