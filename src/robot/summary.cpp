#include "stsp/robot/summary.hpp"

#include "stsp/signal/msd.hpp"
#include "stsp/signal/period.hpp"
#include "stsp/signal/waveform.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <numeric>
#include <unsupported/Eigen/FFT>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/integrate/integrator.hpp"

namespace stsp::robot {

using namespace stsp::signal;

long steps_in(double interval, double dt, const std::string& what) {
  if (!(std::isfinite(interval) && interval > 0))
    throw InputError(fmt::format("{} = {} must be > 0 s", what, interval));
  const double ratio = interval / dt;
  const long n = std::lround(ratio);
  if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-9 * ratio)
    throw InputError(
        fmt::format("{} = {} s is not a whole multiple of the step {} s", what, interval, dt));
  return n;
}

void check_run_length(double duration, double dt, double track_interval, int robots) {
  limits::check_limit(duration / dt, limits::kMaxPhysicsSteps,
                      fmt::format("a run of {} s at the step {} s", duration, dt), "physics steps",
                      "a shorter run or a larger step");
  limits::check_limit(duration / track_interval * robots, limits::kMaxTrackSamples,
                      fmt::format("a run of {} s sampled every {} s for {} robot(s)", duration,
                                  track_interval, robots),
                      "track samples held in memory", "a shorter run or a larger --sample");
}

void ParameterRamp::validate() const {
  if (!(std::isfinite(w0_from) && w0_from > 0 && std::isfinite(z0_from) && z0_from > 0))
    throw InputError(fmt::format("ramp start (w0, z0) = ({}, {}) must be positive", w0_from,
                                 z0_from));
  if (!(std::isfinite(duration) && duration > 0))
    throw InputError(fmt::format("ramp time {} s must be > 0", duration));
  if (!(std::isfinite(start) && start >= 0))
    throw InputError(fmt::format("ramp start time {} s must be >= 0", start));
}

std::array<double, 2> ParameterRamp::at(double t, double w0_to, double z0_to) const {
  const double s = (t - start) / duration;
  if (s <= 0) return {w0_from, z0_from};
  if (s >= 1) return {w0_to, z0_to};
  return {w0_from + s * (w0_to - w0_from), z0_from + s * (z0_to - z0_from)};
}

RunRecord run(World& world, double t_end, double track_interval, double sample_interval,
              const std::function<void(const World&)>& on_sample) {
  RunOptions o;
  o.track_interval = track_interval;
  o.sample_interval = sample_interval;
  o.on_sample = on_sample;
  return run(world, t_end, o);
}

RunRecord run(World& world, double t_end, const RunOptions& o) {
  const double dt = world.config().dt;
  const long track_every = steps_in(o.track_interval, dt, "track interval");
  const long sample_every =
      o.sample_interval > 0 ? steps_in(o.sample_interval, dt, "--sample") : 0;
  if (o.ramp) o.ramp->validate();
  const auto set_parameters = [&] {
    for (int i = 0; i < world.robot_count(); ++i) {
      StspParameters p = world.config().robots[static_cast<std::size_t>(i)].network;
      const auto wz = o.ramp->at(world.time(), p.w0, p.z0);
      p.w0 = wz[0];
      p.z0 = wz[1];
      world.set_network_parameters(i, p);
    }
  };
  if (!(std::isfinite(t_end) && t_end >= world.time()))
    throw InputError(fmt::format("end time {} s lies before the world's time {} s", t_end,
                                 world.time()));
  check_run_length(t_end - world.time(), dt, o.track_interval, world.robot_count());
  const long end = std::lround(t_end / dt);
  if (!(static_cast<double>(end) * dt >= world.time()))
    throw InputError(fmt::format("end time {} s lies before the world's time {} s", t_end,
                                 world.time()));
  RunRecord rec;
  rec.tracks.resize(static_cast<std::size_t>(world.robot_count()));
  for (auto& tr : rec.tracks) tr.interval = o.track_interval;
  const long first = world.steps();
  for (long k = first;; ++k) {
    if (k % track_every == 0) {
      const auto d = world.diagnostics();
      for (int i = 0; i < world.robot_count(); ++i) {
        const auto s = world.robot(i);
        const auto ii = static_cast<std::size_t>(i);
        auto& tr = rec.tracks[ii];
        tr.t.push_back(world.time());
        tr.path.push_back(world.path_length(i));
        tr.xy.push_back({s.position[0], s.position[1]});
        tr.xa.push_back(s.xa);
        tr.xt.push_back(s.xt);
        std::array<double, 9> net{};
        for (std::size_t c = 0; c < 9; ++c) net[c] = s.network[static_cast<Eigen::Index>(c)];
        tr.network.push_back(net);
        tr.max_slider_error = std::max(tr.max_slider_error, d.robot_slider_error[ii]);
        tr.max_kinetic_energy = std::max(tr.max_kinetic_energy, d.robot_kinetic_energy[ii]);
      }
      rec.max_slider_error = std::max(rec.max_slider_error, d.slider_error);
      rec.max_kinetic_energy = std::max(rec.max_kinetic_energy, d.kinetic_energy);
    }
    if (sample_every && k % sample_every == 0 && o.on_sample) o.on_sample(world);
    if (o.progress && k % track_every == 0 && end > first)
      o.progress(static_cast<double>(k - first) / static_cast<double>(end - first));
    if (k >= end) break;
    if (o.ramp) set_parameters();
    world.step();
    if (o.after_step) o.after_step(world);
  }
  return rec;
}

RunSummary summarise(const Track& tr, double transient, double tau_min, double tau_max) {
  std::size_t k0 = 0;
  while (k0 < tr.t.size() && tr.t[k0] < transient - 1e-12) ++k0;
  if (tr.t.size() < k0 + 3)
    throw InputError(fmt::format("transient {} s leaves no samples to analyse (run ends at {} s)",
                                 transient, tr.t.empty() ? 0.0 : tr.t.back()));
  RunSummary s;
  const std::size_t k1 = tr.t.size() - 1;
  s.window = tr.t[k1] - tr.t[k0];
  s.distance = tr.path[k1] - tr.path[k0];
  s.mean_speed = s.distance / s.window;
  s.displacement = std::hypot(tr.xy[k1][0] - tr.xy[k0][0], tr.xy[k1][1] - tr.xy[k0][1]);
  s.xmin = s.xmax = tr.xy[k0][0];
  s.ymin = s.ymax = tr.xy[k0][1];
  for (std::size_t k = k0; k <= k1; ++k) {
    s.xmin = std::min(s.xmin, tr.xy[k][0]);
    s.xmax = std::max(s.xmax, tr.xy[k][0]);
    s.ymin = std::min(s.ymin, tr.xy[k][1]);
    s.ymax = std::max(s.ymax, tr.xy[k][1]);
  }
  const std::vector<std::array<double, 2>> xy(tr.xy.begin() + static_cast<long>(k0), tr.xy.end());
  s.msd = fit_msd(xy, tr.interval, tau_min, tau_max);
  std::vector<std::vector<double>> xa(3);
  std::vector<double> t(tr.t.begin() + static_cast<long>(k0), tr.t.end());
  for (std::size_t k = k0; k <= k1; ++k)
    for (std::size_t c = 0; c < 3; ++c) xa[c].push_back(tr.xa[k][c]);
  // Periods between 0.05 s and a quarter of the window: slower drifts are
  // not an oscillation of the weights.
  s.spectral_period = spectral_period(xa, tr.interval, 0.05, 0.25 * s.window);
  s.weight_period = crossing_period(t, xa[0]);
  return s;
}

}  // namespace stsp::robot

namespace stsp::robot {

TargetSeries isolated_targets(const StspParameters& p, double transient, double t_end,
                              double interval) {
  if (!(transient >= 0 && t_end > transient))
    throw InputError(fmt::format("isolated run [{}, {}] s is empty", transient, t_end));
  if (p.n != 3)
    throw InputError(fmt::format("the robot's network has 3 neurons, not {}", p.n));
  IsolatedNetwork net(p);
  IntegratorOptions io;
  io.rtol = 1e-10;
  io.atol = 1e-12;
  auto integ = make_integrator(net, io);
  integ->reset(0.0, net.default_initial_state());
  if (transient > 0) integ->advance(transient);
  const Trajectory tr = integrate_grid(net, integ->state(), transient, t_end, interval, io);
  TargetSeries out;
  out.t = tr.t;
  Vec xt(3);
  for (Eigen::Index k = 0; k < tr.x.cols(); ++k) {
    net.targets(tr.x.col(k), xt);
    out.xt.push_back({xt[0], xt[1], xt[2]});
  }
  return out;
}

}  // namespace stsp::robot
