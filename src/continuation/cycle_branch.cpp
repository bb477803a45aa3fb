#include "stsp/continuation/cycle_branch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <numbers>
#include <optional>
#include <random>

#include "collocation.hpp"
#include "cycle_engine.hpp"
#include "stsp/core/error.hpp"
#include "stsp/orbit/shooting.hpp"

namespace stsp {

void CycleContinuationOptions::validate() const {
  base.validate();
  if (intervals < 2) throw InputError(fmt::format("mesh intervals = {} must be >= 2", intervals));
  if (max_intervals < intervals)
    throw InputError(fmt::format("max intervals = {} must be >= intervals = {}", max_intervals,
                                 intervals));
  if (!(mesh_tolerance > 0))
    throw InputError(fmt::format("mesh tolerance = {} must be > 0", mesh_tolerance));
  if (degree < 1 || degree > 7)
    throw InputError(fmt::format("collocation degree = {} must be in 1..7", degree));
  integrator.validate();
  if (!(tolerance > 0 && tolerance < 1e-3))
    throw InputError(fmt::format("tolerance = {} must be in (0, 1e-3)", tolerance));
  if (max_iterations < 2)
    throw InputError(fmt::format("max iterations = {} must be >= 2", max_iterations));
  if (!(unit_band > 0)) throw InputError(fmt::format("unit band = {} must be > 0", unit_band));
  if (!(max_period > 0)) throw InputError(fmt::format("max period = {} must be > 0", max_period));
  for (double v : at)
    if (!std::isfinite(v)) throw InputError(fmt::format("--at value {} is not finite", v));
  if (!(end_amplitude >= 0 && end_amplitude < 1))
    throw InputError(fmt::format("end amplitude = {} must be in [0, 1)", end_amplitude));
}

Vec CollocationProfile::state(double t) const {
  detail::Discrete D;
  D.tau = mesh;
  D.x = values;
  D.K = slopes;
  const auto& g = detail::GaussTableau::get(degree);
  double tau = period > 0 ? t / period : 0.0;
  tau -= std::floor(tau);
  Vec y(values.rows()), dy(values.rows());
  D.eval(g, tau, y, dy);
  return y;
}

CycleBranch continue_cycle(const Model& m, ConstVecRef x0, double period,
                           const CycleContinuationOptions& o) {
  o.validate();
  m.check_state(x0, "cycle continuation start");
  if (!(period > 0)) throw InputError(fmt::format("start period {} must be > 0", period));
  const double p0 = m.parameter(o.base.parameter);
  o.base.check_range(m);
  CycleBranch br;
  br.parameter = o.base.parameter;
  ShootingOptions so;
  so.integrator = o.integrator;
  so.tolerance = 1e-10;
  const ShootingResult start = shoot(m, x0, period, so);
  if (!start.converged) {
    br.status = "no periodic orbit at the start: " + start.message;
    br.failed = true;
    return br;
  }
  detail::CycleEngine E(m, o, p0);
  E.run_from_orbit(start.x0(), start.period, br);
  return br;
}

CycleBranch continue_cycle_from_hopf(const Model& m, const SpecialPoint& hopf,
                                     const CycleContinuationOptions& o) {
  o.validate();
  if (hopf.type != "H" || !(hopf.omega > 0))
    throw InputError(fmt::format("a cycle branch starts at a Hopf point, not at a {} point", hopf.type));
  if (o.base.target == hopf.point.p)
    throw InputError(fmt::format("continuation target {} equals the Hopf point's {}", o.base.target,
                                 o.base.parameter));
  CycleBranch br;
  br.parameter = o.base.parameter;
  detail::CycleEngine E(m, o, hopf.point.p);
  E.run_from_hopf(hopf, br);
  return br;
}

CycleBranch continue_cycle_from_special(const Model& m, const CycleSpecialPoint& sp,
                                        const CycleContinuationOptions& o, int direction) {
  o.validate();
  if (sp.type != "PD" && sp.type != "BPC")
    throw InputError(fmt::format("branch switching needs a PD or BPC point, not {}", sp.type));
  if (direction != 1 && direction != -1)
    throw InputError(fmt::format("branch direction {} must be +1 or -1", direction));
  if (sp.orbit.values.size() == 0) throw InputError("the special point carries no orbit");
  CycleBranch br;
  br.parameter = o.base.parameter;
  detail::CycleEngine E(m, o, sp.point.p);
  if (sp.type == "PD") E.run_from_period_doubling(sp, direction, br);
  else E.run_from_branch_point(sp, direction, br);
  return br;
}

}  // namespace stsp
