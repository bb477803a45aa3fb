// From a start to a first picture of the attractor: a cycle with its return
// time on a Poincaré section, an equilibrium, or neither within the time
// allowed.
#include <cmath>
#include <deque>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/orbit/transient.hpp"

namespace stsp {

std::string transient_kind_name(TransientKind k) {
  switch (k) {
    case TransientKind::Cycle: return "cycle";
    case TransientKind::Equilibrium: return "equilibrium";
    case TransientKind::Unresolved: return "unresolved";
  }
  return "?";
}

void TransientOptions::validate() const {
  integrator.validate();
  if (!(std::isfinite(settle) && settle > 0))
    throw InputError(fmt::format("transient settle time = {} must be > 0", settle));
  if (!(std::isfinite(t_max) && t_max > 2 * settle))
    throw InputError(fmt::format("transient t_max = {} must exceed twice the settle time {}",
                                 t_max, settle));
  if (!(return_tolerance > 0))
    throw InputError(fmt::format("return tolerance = {} must be > 0", return_tolerance));
  if (max_multiplicity < 1)
    throw InputError(fmt::format("max multiplicity = {} must be >= 1", max_multiplicity));
  if (!(rest_speed > 0)) throw InputError(fmt::format("rest speed = {} must be > 0", rest_speed));
  if (!(settle_rtol > 0 && settle_rtol < 1))
    throw InputError(fmt::format("settle rtol = {} must lie in (0, 1)", settle_rtol));
}

namespace {

double scaled_distance(const Vec& a, const Vec& b) {
  return ((a - b).array().abs() / (1.0 + a.array().abs())).maxCoeff();
}

}  // namespace

TransientResult detect_oscillation(const Model& m, ConstVecRef start, const TransientOptions& o) {
  o.validate();
  m.check_state(start, "start state");
  const int n = m.dim();
  TransientResult res;
  Vec f(n);
  auto at_rest = [&](const Vec& x) {
    m.rhs(0.0, x, f);
    return f.lpNorm<Eigen::Infinity>() <= o.rest_speed * (1.0 + x.lpNorm<Eigen::Infinity>());
  };
  IntegratorOptions settling = o.integrator;
  settling.rtol = std::max(o.integrator.rtol, o.settle_rtol);
  settling.atol = std::max(o.integrator.atol, 1e-2 * o.settle_rtol);
  auto integ = make_integrator(m, settling);
  long steps = 0;
  auto done = [&](TransientKind kind, Vec x, std::string msg) {
    res.kind = kind;
    res.x = std::move(x);
    res.message = std::move(msg);
    res.time = integ->time();
    res.steps = steps + integ->stats().steps;
    return res;
  };
  integ->reset(0.0, start);
  integ->advance(o.settle);

  // The section: the component with the largest range over a second settle
  // window, at the middle of that range, crossed upwards. Of ranges within
  // 1e-3 of the largest, the first: a symmetric network's neurons have the
  // same range, and which one's sampled range came out largest would depend
  // on where the steps fell.
  Vec lo = integ->state(), hi = integ->state();
  while (integ->time() < 2 * o.settle) {
    integ->step();
    if (integ->time() > 2 * o.settle) break;
    lo = lo.cwiseMin(integ->state());
    hi = hi.cwiseMax(integ->state());
  }
  if (at_rest(integ->state()))
    return done(TransientKind::Equilibrium, integ->state(), "settled to rest");
  const Vec range = hi - lo;
  Eigen::Index k = 0;
  while (range[k] < (1 - 1e-3) * range.maxCoeff()) ++k;
  res.section_component = static_cast<int>(k);
  res.section_level = 0.5 * (lo[k] + hi[k]);
  const double level = res.section_level;
  EventSpec ev;
  ev.count = 1;
  ev.direction = {+1};
  ev.g = [k, level](double, ConstVecRef x, VecRef g) { g[0] = x[k] - level; };
  // The returns at the integrator's tolerances. The window, which only
  // places the section, ran on at the settling run's.
  steps += integ->stats().steps;
  {
    const Vec settled = integ->state();
    const double t = integ->time();
    integ = make_integrator(m, o.integrator);
    integ->set_events(std::move(ev));
    integ->reset(t, settled);
  }

  std::deque<std::pair<double, Vec>> returns;  // the last max_multiplicity + 1 crossings
  double last_gap = o.settle;
  while (integ->time() < o.t_max) {
    const double chunk = std::max(o.settle, 3.0 * last_gap);
    const auto r = integ->advance(std::min(o.t_max, integ->time() + chunk));
    if (!r.event) {
      // No crossing in a long while: the oscillation has died out or moved.
      if (at_rest(integ->state()))
        return done(TransientKind::Equilibrium, integ->state(), "settled to rest");
      continue;
    }
    if (!returns.empty()) last_gap = integ->time() - returns.back().first;
    returns.emplace_back(integ->time(), integ->state());
    if (static_cast<int>(returns.size()) > o.max_multiplicity + 1) returns.pop_front();
    const Vec& x = returns.back().second;
    const int have = static_cast<int>(returns.size()) - 1;
    for (int p = 1; p <= have; ++p) {
      const auto& earlier = returns[returns.size() - 1 - p];
      const double d = scaled_distance(x, earlier.second);
      if (d > o.return_tolerance) continue;
      if (at_rest(x)) return done(TransientKind::Equilibrium, x, "settled to rest on the section");
      res.period = returns.back().first - earlier.first;
      res.returns = p;
      res.return_distance = d;
      return done(TransientKind::Cycle, x,
                  fmt::format("returns to the section after {} crossing(s), T = {:.8g}", p,
                              res.period));
    }
  }
  if (at_rest(integ->state()))
    return done(TransientKind::Equilibrium, integ->state(), "settled to rest");
  return done(TransientKind::Unresolved, integ->state(),
              fmt::format("no periodic return within t = {:g} (chaotic, quasi-periodic, a long "
                          "period or a slow transient)",
                          o.t_max));
}

}  // namespace stsp
