#include "stsp/robot/continuation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/starts.hpp"

namespace stsp::robot {

namespace {

double lag_min(const StageOptions& o) {
  return o.tau_min < 0 ? std::min(10.0, o.measure / 40.0) : o.tau_min;
}
double lag_max(const StageOptions& o) { return o.tau_max < 0 ? 0.25 * o.measure : o.tau_max; }

}  // namespace

void StageOptions::validate(double dt) const {
  if (!(std::isfinite(settle) && settle >= 0))
    throw InputError(fmt::format("--settle {} s must be >= 0", settle));
  if (!(std::isfinite(measure) && measure > 0))
    throw InputError(fmt::format("--measure {} s must be > 0", measure));
  (void)steps_in(sample, dt, "--sample");
  (void)steps_in(settle + measure, dt, "--settle + --measure");
  if (ramp) {
    ramp->validate();
    if (ramp->start + ramp->duration > settle + 1e-12)
      throw InputError(fmt::format("the ramp of {} s ends after the settle time of {} s: the "
                                   "measure window would include it",
                                   ramp->start + ramp->duration, settle));
  }
  if (lyapunov) {
    lyapunov->validate();
    (void)steps_in(lyapunov->interval, dt, "--lyapunov-interval");
  }
  const double lo = lag_min(*this), hi = lag_max(*this);
  if (!(lo > 0 && hi > lo && hi <= 0.5 * measure))
    throw InputError(fmt::format("MSD lags {} s and {} s must satisfy 0 < min < max <= half the "
                                 "measure window ({} s)",
                                 lo, hi, 0.5 * measure));
}

StageResult run_stage(const WorldConfig& config, const WorldSnapshot* from,
                      const StageOptions& o) {
  World w(config);
  if (from) w.restore(*from);
  StageResult r;
  r.start_time = w.time();
  MeasureOptions mo;
  mo.transient = o.settle;
  mo.t_end = o.settle + o.measure;
  mo.sample = o.sample;
  mo.tau_min = lag_min(o);
  mo.tau_max = lag_max(o);
  mo.ramp = o.ramp;
  mo.lyapunov = o.lyapunov;
  try {
    auto m = measure_run(w, config, mo);
    r.summary = m.summaries.front();
    r.mode = std::move(m.modes.front());
    r.lyapunov = m.lyapunov;
    r.end = w.snapshot();
  } catch (const NumericalError& e) {
    StageResult failed;
    failed.failure = e.what();
    failed.start_time = r.start_time;
    return failed;
  }
  return r;
}

SweepDirection parse_sweep_direction(const std::string& name) {
  if (name == "up") return SweepDirection::Up;
  if (name == "down") return SweepDirection::Down;
  if (name == "both") return SweepDirection::Both;
  throw InputError(fmt::format("--direction '{}' must be up, down or both", name));
}

std::string sweep_direction_name(SweepDirection d) {
  switch (d) {
    case SweepDirection::Up: return "up";
    case SweepDirection::Down: return "down";
    case SweepDirection::Both: return "both";
  }
  return "";
}

void RobotScanOptions::validate(double dt) const {
  if (!(std::isfinite(ramp_time) && ramp_time >= 0))
    throw InputError(fmt::format("--ramp-time {} s must be >= 0", ramp_time));
  if (ramp_time > stage.settle)
    throw InputError(fmt::format("--ramp-time {} s must not exceed --settle {} s: the measure "
                                 "window would include the ramp",
                                 ramp_time, stage.settle));
  StageOptions s = stage;
  s.ramp.reset();
  s.validate(dt);
}

RobotScan::RobotScan(WorldConfig base, ScanAxis w0, ScanAxis z0, RobotScanOptions options)
    : base_(std::move(base)), w0_(std::move(w0)), z0_(std::move(z0)), o_(std::move(options)) {
  if (base_.robots.size() != 1)
    throw InputError(fmt::format("a robot scan runs one robot, not {}", base_.robots.size()));
  for (const auto* a : {&w0_, &z0_})
    if (!(a->lo > 0 && a->hi > 0))
      throw InputError(fmt::format("--{} {} must stay positive", a->name, a->spec()));
  base_.validate();
  o_.validate(base_.dt);
  // Every point's configuration must be valid before anything runs.
  for (int l = 0; l < lines(); ++l)
    for (int k = 0; k < line_length(); ++k) config_at(l, k).validate();
}

WorldConfig RobotScan::config_at(int l, int k) const {
  WorldConfig c = base_;
  c.robots.front().network.w0 = w0_.value(l);
  c.robots.front().network.z0 = z0_.value(k);
  return c;
}

SweepCell RobotScan::point(int l, int k, const SweepCell* previous, int previous_k) const {
  SweepCell cell;
  StageOptions so = o_.stage;
  so.ramp.reset();
  const WorldSnapshot* from = nullptr;
  if (previous && previous->result.failure.empty()) {
    from = &previous->result.end;
    cell.from = l * line_length() + previous_k;
    if (o_.ramp_time > 0) {
      ParameterRamp r;
      r.w0_from = w0_.value(l);
      r.z0_from = z0_.value(previous_k);
      r.duration = o_.ramp_time;
      so.ramp = r;
    }
  }
  cell.result = run_stage(config_at(l, k), from, so);
  return cell;
}

std::vector<RobotScanPoint> RobotScan::line(int l) const {
  const int n = line_length();
  std::vector<RobotScanPoint> pts(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& p = pts[static_cast<std::size_t>(k)];
    p.index = l * n + k;
    p.w0 = w0_.value(l);
    p.z0 = z0_.value(k);
  }
  const bool up = o_.direction != SweepDirection::Down;
  const bool down = o_.direction != SweepDirection::Up;
  if (up) {
    const SweepCell* prev = nullptr;
    for (int k = 0; k < n; ++k) {
      auto& p = pts[static_cast<std::size_t>(k)];
      p.up = point(l, k, prev, k - 1);
      prev = &*p.up;
    }
  }
  if (down) {
    const SweepCell* prev = nullptr;
    for (int k = n - 1; k >= 0; --k) {
      auto& p = pts[static_cast<std::size_t>(k)];
      p.down = point(l, k, prev, k + 1);
      prev = &*p.down;
    }
  }
  // The final states were needed only by the next point of the sweep.
  for (auto& p : pts) {
    if (p.up) p.up->result.end = {};
    if (p.down) p.down->result.end = {};
  }
  return pts;
}

std::string RobotScan::definition() const {
  const auto& c = base_;
  const auto& r = c.robots.front();
  const auto& p = r.network;
  const auto& s = o_.stage;
  std::string lyap = "off";
  if (s.lyapunov)
    lyap = fmt::format("d0={:.17g} interval={:.17g} blocks={}", s.lyapunov->d0,
                       s.lyapunov->interval, s.lyapunov->blocks);
  return fmt::format(
      "robot stsp gamma={:.17g} a={:.17g} umax={:.17g} tu={:.17g} tphi={:.17g} p={:.17g} "
      "r={:.17g} static={}; world dt={:.17g} gravity={:.17g} actuator={} controller_step={} "
      "noise={:.17g} seed={} quick={} limit={:.17g}; lines w0={}; along z0={}; direction {}; "
      "settle={:.17g} measure={:.17g} ramp={:.17g} sample={:.17g} lags={:.17g},{:.17g}; "
      "lyapunov {}",
      p.gamma, p.a, p.umax, p.tu, p.tphi, p.p, p.r, p.static_synapses ? 1 : 0, c.dt, c.gravity,
      actuator_name(c.actuator), controller_step_name(c.controller_step), r.noise_sigma, c.seed,
      c.quick_iterations, c.world_limit, w0_.spec(), z0_.spec(),
      sweep_direction_name(o_.direction), s.settle, s.measure, o_.ramp_time, s.sample,
      lag_min(s), lag_max(s), lyap);
}

std::optional<bool> hysteresis(const RobotScanPoint& p) {
  if (!p.up || !p.down || !p.up->result.failure.empty() || !p.down->result.failure.empty())
    return std::nullopt;
  return !same_mode(p.up->result.mode, p.down->result.mode);
}

}  // namespace stsp::robot
