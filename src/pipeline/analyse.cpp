#include "stsp/pipeline/analyse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/orbit/character.hpp"
#include "stsp/pipeline/compare.hpp"
#include "stsp/signal/period.hpp"
#include "stsp/signal/waveform.hpp"

namespace stsp {

void EmbodiedOptions::validate() const {
  if (!(std::isfinite(t_end) && t_end >= 0))
    throw InputError(fmt::format("--robot-t-end {} must be >= 0 s", t_end));
  if (t_end > 0 && !(std::isfinite(transient) && transient >= 0 && transient < t_end))
    throw InputError(fmt::format("--robot-transient {} s must lie in [0, --robot-t-end {} s)",
                                 transient, t_end));
  if (starts < 0) throw InputError(fmt::format("--robot-starts {} must be >= 0", starts));
  if (threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", threads));
  if (t_end > 0) {
    const robot::SurveyOptions defaults;
    robot::check_run_length(t_end, robot::WorldConfig{}.dt, defaults.sample, 1);
  }
}

void SetAnalysisOptions::validate() const {
  robot.validate();
  integrator.validate();
  if (!(lyapunov_duration >= 0 && std::isfinite(lyapunov_duration)))
    throw InputError(fmt::format("--lyapunov-duration {} must be >= 0 s", lyapunov_duration));
  limits::check_limit(lyapunov_duration, limits::kMaxLyapunovSeconds,
                      fmt::format("--lyapunov-duration {} s", lyapunov_duration),
                      "s of simulated time", "one average per set");
  // The analysed window is sampled every 1 ms (3-neuron network: 10 numbers).
  limits::check_limit((window / 1e-3 + 2) * 10, limits::kMaxSeriesValues,
                      fmt::format("--window {} s sampled every 1 ms", window),
                      "numbers held in memory", "a shorter window");
  if (!(transient >= 0 && std::isfinite(transient) && window > 1 && std::isfinite(window)))
    throw InputError(
        fmt::format("--transient {} must be >= 0 and --window {} > 1 s", transient, window));
}

SimulatedRun simulated_run(const Model& m, double transient, double window,
                           const IntegratorOptions& io) {
  auto integ = make_integrator(m, io);
  integ->reset(0.0, m.default_initial_state());
  integ->advance(transient);
  const Trajectory tr = integrate_grid(m, integ->state(), transient, transient + window, 1e-3, io);
  SimulatedRun s;
  const auto x1 = tr.x.row(0);
  s.x_range = x1.maxCoeff() - x1.minCoeff();
  const std::vector<double> v(x1.begin(), x1.end());
  const signal::PeriodEstimate pe = signal::crossing_period(tr.t, v);
  if (!std::isfinite(pe.period)) return s;
  s.period = pe.period;
  s.period_jitter = pe.jitter;
  // Order of the units' maxima within the last full cycle.
  const double t_b = pe.last_crossing, t_a = t_b - pe.period;
  const int n = m.units() > 0 ? m.units() : 1;
  std::vector<std::pair<double, int>> peaks;
  for (int i = 0; i < n; ++i) {
    double best = -INFINITY, tbest = 0;
    for (Eigen::Index k = 0; k < x1.size(); ++k)
      if (tr.t[k] >= t_a && tr.t[k] < t_b && tr.x(i, k) > best) {
        best = tr.x(i, k);
        tbest = tr.t[k];
      }
    peaks.emplace_back(tbest, i);
  }
  std::sort(peaks.begin(), peaks.end());
  std::vector<int> order;
  for (const auto& [t, i] : peaks) order.push_back(i);
  s.peak_order = peak_order_text(order);
  return s;
}

SetAnalysis analyse_set(const Model& m, const StspParameters* stsp_params,
                        const SetAnalysisOptions& o) {
  o.validate();
  SetAnalysis a;
  a.run = simulated_run(m, o.transient, o.window, o.integrator);
  if (stsp_params) {
    StspParameters q = *stsp_params;
    q.static_synapses = true;
    a.has_static = true;
    a.static_x_range = simulated_run(*make_model("stsp", q), o.transient, o.window, o.integrator).x_range;
  }
  if (o.lyapunov_duration > 0) {
    // `stsp lyapunov`'s defaults but a shorter average.
    LyapunovOptions lo;
    lo.duration = o.lyapunov_duration;
    try {
      const auto r = lyapunov_spectrum(m, m.default_initial_state(), lo);
      a.has_lyapunov = true;
      a.lambda1 = r.exponents.front();
      a.lambda1_se = r.standard_errors.front();
      a.verdict = r.verdict;
    } catch (const NumericalError& e) {
      a.lyapunov_status = fmt::format("failed: {}", e.what());
    }
  }
  a.attractor = find_attractor(m, m.default_initial_state(), OrbitOptions{});
  if (stsp_params && stsp_params->n == 3 && o.robot.t_end > 0)
    a.robot = analyse_embodied(*stsp_params, o.robot);
  return a;
}

std::string EmbodiedAnalysis::modes_text() const {
  std::string s;
  for (const auto& g : modes) {
    const auto& m = runs[g.example].mode;
    if (!s.empty()) s += "; ";
    s += robot::mode_name(m.mode) + " " + robot::symmetry_name(m.symmetry);
    if (std::isfinite(m.period)) s += fmt::format(" {:.4g} s", m.period);
    s += fmt::format(" {}/{}", g.count, runs.size());
  }
  return s;
}

EmbodiedAnalysis analyse_embodied(const StspParameters& p, const EmbodiedOptions& o) {
  using namespace robot;
  o.validate();
  EmbodiedAnalysis e;
  e.done = true;
  e.status = "ok";
  SurveyOptions so;
  so.t_end = o.t_end;
  so.transient = o.transient;
  const double window = o.t_end - o.transient;
  so.tau_min = std::min(10.0, window / 40.0);
  so.tau_max = 0.25 * window;
  so.threads = o.threads;
  WorldConfig ground;
  ground.robots.front().network = p;
  const RobotStart home{OpenNetwork(p).default_initial_state(), 0.0};
  e.ground = survey_starts(ground, {home}, so).front();
  if (o.starts > 0) {
    // The default start first, then the random ones.
    e.runs = {e.ground};
    for (auto& r : survey_starts(ground, random_robot_starts(p, o.starts, o.seed), so))
      e.runs.push_back(std::move(r));
    e.modes = distinct_modes(e.runs);
  }
  // Suspended: the targets' cycle against the isolated network's.
  WorldConfig air = ground;
  air.layout = open_layout(false);
  air.gravity = 0.0;
  try {
    World w(air);
    const auto rec = run(w, o.t_end, so.sample);
    const auto suspended = track_oscillation(rec.tracks.front(), o.transient);
    const auto iso_series = isolated_targets(p, o.transient, o.t_end, so.sample);
    const auto iso = signal::oscillation(iso_series.t, iso_series.xt);
    if (!suspended.cycle[0].empty() && !iso.cycle[0].empty()) {
      e.air_correlation = signal::match_waveforms(iso.cycle, suspended.cycle).correlation;
      e.air_period_ratio = suspended.period.period / iso.period.period;
    }
  } catch (const NumericalError& err) {
    e.status = fmt::format("failed in air: {}", err.what());
  }
  if (!e.ground.failure.empty()) e.status = fmt::format("failed on the ground: {}", e.ground.failure);
  return e;
}

}  // namespace stsp
