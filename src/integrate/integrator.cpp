#include "stsp/integrate/integrator.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/integrate/cvode_integrator.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/integrate/odeint_integrator.hpp"

namespace stsp {

std::vector<std::string> method_names() {
  return {"bdf", "adams", "dopri5", "rosenbrock4", "rkf78"};
}

Method parse_method(const std::string& name) {
  if (name == "bdf") return Method::Bdf;
  if (name == "adams") return Method::Adams;
  if (name == "dopri5") return Method::Dopri5;
  if (name == "rosenbrock4") return Method::Rosenbrock4;
  if (name == "rkf78") return Method::Rkf78;
  throw InputError(fmt::format("unknown integrator '{}' (known: {})", name,
                               fmt::join(method_names(), ", ")));
}

std::string method_name(Method m) {
  switch (m) {
    case Method::Bdf: return "bdf";
    case Method::Adams: return "adams";
    case Method::Dopri5: return "dopri5";
    case Method::Rosenbrock4: return "rosenbrock4";
    case Method::Rkf78: return "rkf78";
  }
  return "?";
}

bool is_cvode(Method m) { return m == Method::Bdf || m == Method::Adams; }

std::vector<std::string> linear_solver_names() { return {"auto", "dense", "krylov"}; }

LinearSolver parse_linear_solver(const std::string& name) {
  if (name == "auto") return LinearSolver::Auto;
  if (name == "dense") return LinearSolver::Dense;
  if (name == "krylov") return LinearSolver::Krylov;
  throw InputError(fmt::format("unknown linear solver '{}' (known: {})", name,
                               fmt::join(linear_solver_names(), ", ")));
}

std::string linear_solver_name(LinearSolver s) {
  switch (s) {
    case LinearSolver::Auto: return "auto";
    case LinearSolver::Dense: return "dense";
    case LinearSolver::Krylov: return "krylov";
  }
  return "?";
}

LinearSolver choose_linear_solver(const Model& m, LinearSolver requested) {
  if (requested != LinearSolver::Auto) return requested;
  return m.dim() >= kKrylovFromDim && m.structured_jacobian() ? LinearSolver::Krylov
                                                              : LinearSolver::Dense;
}

void IntegratorOptions::validate() const {
  if (!(std::isfinite(rtol) && rtol > 0 && rtol < 1))
    throw InputError(fmt::format("rtol = {} must lie in (0, 1)", rtol));
  if (!(std::isfinite(atol) && atol > 0))
    throw InputError(fmt::format("atol = {} must be > 0", atol));
  if (!(std::isfinite(max_step) && max_step >= 0))
    throw InputError(fmt::format("max step = {} must be >= 0 (0: no limit)", max_step));
  if (max_steps <= 0) throw InputError(fmt::format("max steps = {} must be > 0", max_steps));
}

std::unique_ptr<Integrator> make_integrator(const Model& m, const IntegratorOptions& opts) {
  if (is_cvode(opts.method)) return std::make_unique<CvodeIntegrator>(m, opts);
  return std::make_unique<OdeintIntegrator>(m, opts);
}

Trajectory integrate_grid(const Model& m, ConstVecRef x0, double t0, double t_end, double dt,
                          const IntegratorOptions& opts) {
  if (!std::isfinite(t0)) throw InputError(fmt::format("start time {} is not finite", t0));
  if (!(std::isfinite(t_end) && t_end > t0))
    throw InputError(fmt::format("end time {} must be a finite number > start time {}", t_end, t0));
  if (!(std::isfinite(dt) && dt > 0))
    throw InputError(fmt::format("sampling interval dt = {} must be > 0", dt));
  const double span = t_end - t0;
  // Grid times are t0 + k dt (not accumulated, so no drift); t_end closes the grid.
  // Counted in double first: span / dt may exceed every integer type.
  const double samples = std::floor(span / dt * (1.0 + 1e-12));
  limits::check_limit((samples + 2) * (m.dim() + 1), limits::kMaxSeriesValues,
                      fmt::format("the series from {} s to {} s at dt = {} s ({:.4g} samples of "
                                  "{} numbers)",
                                  t0, t_end, dt, samples + 2, m.dim() + 1),
                      "numbers held in memory", "choose a larger dt or a shorter run");
  const auto count = static_cast<long>(samples);
  std::vector<double> times;
  times.reserve(count + 2);
  for (long k = 0; k <= count; ++k) times.push_back(t0 + static_cast<double>(k) * dt);
  if (t_end - times.back() > 1e-9 * dt) times.push_back(t_end);
  else times.back() = t_end;

  auto integ = make_integrator(m, opts);
  integ->reset(t0, x0);
  Trajectory tr;
  tr.t = times;
  tr.x.resize(m.dim(), static_cast<Eigen::Index>(times.size()));
  tr.x.col(0) = x0;
  for (std::size_t k = 1; k < times.size(); ++k) {
    integ->advance(times[k]);
    tr.x.col(static_cast<Eigen::Index>(k)) = integ->state();
  }
  return tr;
}

}  // namespace stsp
