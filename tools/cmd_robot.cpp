// `stsp robot`: the closed loop, sphere robots on ODE driven by the STSP
// network. A summary row per preset and robot (distance, speed, bounding box,
// MSD exponent, weight period, the embodied mode with its evidence and,
// with --lyapunov, the closed loop's largest Lyapunov exponent), optionally
// the time series of one run and its saved state; with --starts K one row
// per distinct mode reached from K random starts; or (--compare) the isolated
// network next to the robot in air and on the ground.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/scan/engine.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/continuation.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/mode.hpp"
#include "stsp/robot/starts.hpp"
#include "stsp/robot/state.hpp"
#include "stsp/robot/summary.hpp"
#include "stsp/signal/waveform.hpp"

namespace stsp::cli {

namespace {

using namespace stsp::robot;
using namespace stsp::signal;

struct RobotOptions {
  ModelOptions model;
  OutputOptions output;
  double t_end = 600.0, dt = 0.001, sample = 0.01;
  std::optional<double> transient;         // default: a tenth of t_end
  std::optional<double> tau_min, tau_max;  // default: see msd_lags
  std::string series, environment = "open", map, actuator = "spring", controller_step = "rk4";
  double cell = 1.0, arena_width = 6.0, arena_height = 6.0, noise = 0.0, servo_ki = 0.0;
  std::optional<double> servo_kd;  // default: critical damping
  std::optional<double> gravity;
  int blocks = 0, robots = 1, quick = 0;
  double world_limit = 1e4;
  std::uint64_t seed = 1;
  bool compare = false;
  // Starts: each given once for every robot or once per robot.
  std::vector<std::string> x0, position, velocity, spin;
  std::string heading;
  std::string save_state, load_state;
  bool explain = false;
  bool lyapunov = false;
  double lyapunov_interval = 1.0, lyapunov_d0 = 1e-7;
  int starts = 0, threads = 1;
  std::string ramp_from;
  std::optional<double> ramp_time;
  std::string noise_ramp;
  double hold = 200.0;
};

// The ramp of --ramp-from and --ramp-time, starting with the run.
std::optional<ParameterRamp> ramp_of(const RobotOptions& o) {
  if (o.ramp_from.empty() != !o.ramp_time)
    throw InputError("--ramp-from and --ramp-time go together");
  if (o.ramp_from.empty()) return std::nullopt;
  const auto v = parse_double_list(o.ramp_from, "--ramp-from");
  if (v.size() != 2)
    throw InputError(fmt::format("--ramp-from '{}' has {} values, not 2 (w0,z0)", o.ramp_from,
                                 v.size()));
  ParameterRamp r;
  r.w0_from = v[0];
  r.z0_from = v[1];
  r.duration = *o.ramp_time;
  if (!(std::isfinite(r.duration) && r.duration > 0))
    throw InputError(fmt::format("--ramp-time {} s must be > 0", r.duration));
  r.validate();
  if (!(r.duration < o.t_end))
    throw InputError(fmt::format("--ramp-time {} s must be shorter than --t-end {} s", r.duration,
                                 o.t_end));
  return r;
}

Cell num(double v) { return std::isfinite(v) ? Cell(v) : Cell(); }

// The entry of a per-robot option for robot i: the same for all robots when
// given once, robot i's when given once per robot.
template <typename T>
const T* for_robot(const std::vector<T>& given, std::size_t i, std::size_t robots,
                   const std::string& flag) {
  if (given.empty()) return nullptr;
  if (given.size() != 1 && given.size() != robots)
    throw InputError(fmt::format("{} is given {} times for {} robots: give it once, or once per "
                                 "robot",
                                 flag, given.size(), robots));
  return &given[given.size() == 1 ? 0 : i];
}

template <std::size_t N>
std::array<double, N> parse_vector(const std::string& text, const std::string& what,
                                   const std::string& names) {
  const auto v = parse_double_list(text, what);
  if (v.size() != N)
    throw InputError(fmt::format("{} '{}' has {} values, not {} ({})", what, text, v.size(), N,
                                 names));
  std::array<double, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

void apply_starts(const RobotOptions& o, std::vector<RobotConfig>& robots) {
  const std::size_t n = robots.size();
  const std::vector<std::string> headings =
      o.heading.empty() ? std::vector<std::string>{} : split(o.heading, ',');
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = robots[i];
    if (const auto* x = for_robot(o.x0, i, n, "--x0")) {
      const auto v = parse_double_list(*x, "--x0");
      if (v.size() != 9)
        throw InputError(fmt::format("--x0 '{}' has {} values, not 9 (x1,x2,x3,u1,u2,u3,phi1,"
                                     "phi2,phi3)",
                                     *x, v.size()));
      r.initial_network = Eigen::Map<const Vec>(v.data(), 9);
    }
    if (const auto* x = for_robot(o.position, i, n, "--position"))
      r.start = parse_vector<2>(*x, "--position", "x,y in m");
    if (const auto* x = for_robot(o.velocity, i, n, "--velocity"))
      r.velocity = parse_vector<3>(*x, "--velocity", "vx,vy,vz in m/s");
    if (const auto* x = for_robot(o.spin, i, n, "--spin"))
      r.angular_velocity = parse_vector<3>(*x, "--spin", "wx,wy,wz in rad/s");
    if (const auto* h = for_robot(headings, i, n, "--heading"))
      r.heading = parse_double(*h, "--heading");
  }
}


WorldConfig world_config(const RobotOptions& o, const StspParameters& p, EnvironmentKind env) {
  if (o.robots < 1) throw InputError(fmt::format("--robots {} must be >= 1", o.robots));
  WorldConfig c;
  c.dt = o.dt;
  c.actuator = parse_actuator(o.actuator);
  c.controller_step = parse_controller_step(o.controller_step);
  if (o.servo_kd) {
    // The library reads a negative gain as "the default"; a user's is an error.
    if (!(*o.servo_kd >= 0))
      throw InputError(fmt::format("--servo-kd {} s must be >= 0", *o.servo_kd));
    c.servo.kd = *o.servo_kd;
  }
  c.servo.ki = o.servo_ki;
  c.seed = o.seed;
  c.quick_iterations = o.quick;
  c.world_limit = o.world_limit;
  switch (env) {
    case EnvironmentKind::Open: c.layout = open_layout(true, o.robots); break;
    case EnvironmentKind::Air:
      c.layout = open_layout(false, o.robots);
      c.gravity = 0.0;
      break;
    case EnvironmentKind::Arena:
      c.layout = arena_layout(o.arena_width, o.arena_height, o.blocks, o.seed, o.robots);
      break;
    case EnvironmentKind::Maze:
      c.layout = load_maze(o.map.empty() ? default_maze_path() : std::filesystem::path(o.map),
                           o.cell);
      break;
  }
  if (o.gravity) c.gravity = *o.gravity;
  RobotConfig r;
  r.network = p;
  r.noise_sigma = o.noise;
  c.robots.assign(static_cast<std::size_t>(o.robots), r);
  apply_starts(o, c.robots);
  c.validate();
  return c;
}

// The transient defaults to a tenth of the run, after the ramp if there is
// one; the analysed window never includes the ramp.
void check_times(const RobotOptions& o, double& transient) {
  if (!(std::isfinite(o.t_end) && o.t_end > 0))
    throw InputError(fmt::format("--t-end {} must be > 0 s", o.t_end));
  const auto ramp = ramp_of(o);
  const double ramp_end = ramp ? ramp->duration : 0.0;
  transient = o.transient ? *o.transient : ramp_end + 0.1 * (o.t_end - ramp_end);
  if (!(std::isfinite(transient) && transient >= 0))
    throw InputError(fmt::format("--transient {} s must be >= 0", transient));
  if (!(transient < o.t_end))
    throw InputError(
        fmt::format("--transient {} s must be shorter than --t-end {} s", transient, o.t_end));
  if (transient < ramp_end)
    throw InputError(fmt::format("--transient {} s ends inside the ramp of {} s: the analysed "
                                 "window would include it",
                                 transient, ramp_end));
}

void msd_lags(const RobotOptions& o, double transient, double& tau_min, double& tau_max) {
  const double window = o.t_end - transient;
  tau_min = o.tau_min ? *o.tau_min : std::min(10.0, window / 40.0);
  tau_max = o.tau_max ? *o.tau_max : 0.25 * window;
  if (!(tau_min > 0 && tau_max > tau_min && tau_max <= 0.5 * window))
    throw InputError(fmt::format(
        "MSD lags --msd-tau-min {} s and --msd-tau-max {} s must satisfy 0 < min < max <= "
        "half the analysed window ({} s)",
        tau_min, tau_max, 0.5 * window));
}

// The options of --lyapunov, checked; none without it.
std::optional<ClosedLoopLyapunovOptions> lyapunov_of(const RobotOptions& o) {
  if (!o.lyapunov) return std::nullopt;
  ClosedLoopLyapunovOptions lo;
  lo.interval = o.lyapunov_interval;
  lo.d0 = o.lyapunov_d0;
  lo.validate();
  (void)steps_in(o.lyapunov_interval, o.dt, "--lyapunov-interval");
  return lo;
}

void series_rows(TableWriter& w, const World& world, const std::vector<std::string>& columns) {
  for (int i = 0; i < world.robot_count(); ++i)
    w.row(report::cells_in_order(report::robot_sample_record(world, i), columns));
}

void run_summary(const RobotOptions& o, std::vector<ModelCase>& cases) {
  double transient;
  check_times(o, transient);
  const EnvironmentKind env = parse_environment(o.environment);
  const Format f = o.output.resolve_format();
  if (!o.series.empty() && cases.size() != 1)
    throw InputError("--series writes the time series of one run: select a single preset");
  const bool stateful = !o.save_state.empty() || !o.load_state.empty();
  if (stateful && cases.size() != 1)
    throw InputError("--save-state and --load-state hold the world of one run: select a single "
                     "preset");
  if (stateful && o.quick > 0)
    throw InputError("--quick-step draws on ODE's process-wide random generator, which a state "
                     "file cannot hold: use the direct solver (--quick-step 0) with "
                     "--save-state or --load-state");
  if (o.lyapunov && o.quick > 0)
    throw InputError("--lyapunov needs the direct solver: --quick-step reorders constraints "
                     "with ODE's process-wide random generator, which the two copies would share");
  const auto is_stdout = [](const std::string& p) { return p.empty() || p == "-"; };
  if (o.series == "-" && is_stdout(o.output.output))
    throw InputError("--series - and the summary would both go to stdout: give --output FILE");
  if (o.save_state == "-" || (!o.save_state.empty() && o.save_state == o.output.output))
    throw InputError("--save-state needs a file of its own");
  const auto lyapunov_options = lyapunov_of(o);
  // Every configuration is checked before anything runs or is written.
  std::vector<WorldConfig> configs;
  for (const auto& c : cases) configs.push_back(world_config(o, c.params, env));
  (void)steps_in(o.sample, o.dt, "--sample");
  check_run_length(o.t_end, o.dt, o.sample, o.robots);
  double tau_min, tau_max;
  msd_lags(o, transient, tau_min, tau_max);
  // A loaded state is read before any output exists.
  std::optional<World> loaded;
  if (!o.load_state.empty()) {
    loaded.emplace(configs.front());
    load_state(*loaded, o.load_state);
  }

  std::unique_ptr<OutputFile> series_file;
  std::unique_ptr<TableWriter> series;
  if (!o.series.empty()) {
    series_file = std::make_unique<OutputFile>(o.series);
    series = std::make_unique<TableWriter>(series_file->stream(), f,
                                           report::robot_sample_columns(), o.output.precision);
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::robot_summary_columns(), o.output.precision);
  std::unique_ptr<OutputFile> state_file;
  int failed = 0;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                o.environment, o.actuator};
    World world = loaded ? std::move(*loaded) : World(configs[ci]);
    // Times count from the start of this run, which a loaded state moves.
    const double t0 = world.time();
    RunRecord rec;
    std::optional<ClosedLoopLyapunovResult> lyap;
    try {
      RunOptions ro;
      ro.track_interval = o.sample;
      ro.sample_interval = series ? o.sample : 0.0;
      ro.on_sample = [&](const World& wd) { series_rows(*series, wd, series->columns()); };
      ro.ramp = ramp_of(o);
      if (ro.ramp) ro.ramp->start = t0;
      std::unique_ptr<ClosedLoopLyapunov> tracker;
      if (lyapunov_options) {
        auto lo = *lyapunov_options;
        lo.start = t0 + transient;
        tracker = std::make_unique<ClosedLoopLyapunov>(world, lo);
        ro.after_step = [&](const World& wd) { tracker->after_step(wd); };
      }
      rec = run(world, t0 + o.t_end, ro);
      if (tracker) lyap = tracker->result();
    } catch (const NumericalError& e) {
      // A single run fails as a whole, nothing written; of several, the
      // failed one is a row and the status says that one failed.
      if (series || stateful || cases.size() == 1) throw;
      w.row(report::cells_in_order(report::robot_failure_record(id, e.what()), w.columns()));
      ++failed;
      continue;
    }
    for (std::size_t r = 0; r < rec.tracks.size(); ++r) {
      const auto& tr = rec.tracks[r];
      const auto s = summarise(tr, t0 + transient, tau_min, tau_max);
      ModeContext ctx = mode_context(configs[ci], static_cast<int>(r));
      if (lyap && std::isfinite(lyap->standard_error)) {
        ctx.lyapunov = lyap->exponent;
        ctx.lyapunov_se = lyap->standard_error;
      }
      const ModeResult m = classify_mode(tr, t0 + transient, ctx);
      if (o.explain)
        std::fprintf(stderr, "%s robot %zu: %s: %s\n", c.label.c_str(), r + 1,
                     mode_name(m.mode).c_str(), m.reason.c_str());
      w.row(report::cells_in_order(
          report::robot_summary_record(id, static_cast<int>(r + 1), s, rec,
                                       world.solver_messages(), m, lyap ? &*lyap : nullptr),
          w.columns()));
    }
    if (!o.save_state.empty()) {
      state_file = std::make_unique<OutputFile>(o.save_state);
      state_file->stream() << state_json(world);
    }
  }
  w.finish();
  if (series) {
    series->finish();
    series_file->commit();
  }
  if (state_file) state_file->commit();
  out.commit();
  // The rule after the results: a failure stays one line.
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
  if (failed)
    throw NumericalError(fmt::format("{} of {} runs failed; see the status column", failed,
                                     cases.size()));
}

// --starts K: one row per distinct embodied mode reached from K seeded starts.
void run_starts(const RobotOptions& o, std::vector<ModelCase>& cases) {
  double transient;
  check_times(o, transient);
  const EnvironmentKind env = parse_environment(o.environment);
  const Format f = o.output.resolve_format();
  if (!o.series.empty() || !o.save_state.empty() || !o.load_state.empty())
    throw InputError("--starts runs many worlds: --series, --save-state and --load-state take one");
  if (o.robots != 1) throw InputError("--starts varies the start of one robot: use --robots 1");
  if (!o.x0.empty() || !o.heading.empty())
    throw InputError("--starts draws the network start and heading: no --x0 or --heading");
  if (o.lyapunov && o.quick > 0)
    throw InputError("--lyapunov needs the direct solver (--quick-step 0)");
  if (o.threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", o.threads));
  SurveyOptions so;
  so.t_end = o.t_end;
  so.transient = transient;
  so.sample = o.sample;
  (void)steps_in(o.sample, o.dt, "--sample");
  check_run_length(o.t_end, o.dt, o.sample, o.robots);
  msd_lags(o, transient, so.tau_min, so.tau_max);
  so.ramp = ramp_of(o);
  if (const auto lo = lyapunov_of(o)) {
    so.lyapunov = true;
    so.lyapunov_options = *lo;
  }
  so.threads = o.threads;
  std::vector<WorldConfig> configs;
  std::vector<std::vector<RobotStart>> starts;
  for (const auto& c : cases) {
    configs.push_back(world_config(o, c.params, env));
    starts.push_back(random_robot_starts(c.params, o.starts, o.seed));
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::robot_mode_group_columns(), o.output.precision);
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                o.environment, o.actuator};
    const auto runs = survey_starts(configs[ci], starts[ci], so);
    const auto groups = distinct_modes(runs);
    const int failed = static_cast<int>(std::count_if(
        runs.begin(), runs.end(), [](const SurveyRun& r) { return !r.failure.empty(); }));
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto& r = runs[groups[g].example];
      w.row(report::cells_in_order(
          report::robot_mode_group_record(id, static_cast<int>(g + 1),
                                          static_cast<int>(groups[g].example + 1), r,
                                          groups[g].count, o.starts, failed),
          w.columns()));
      if (o.explain)
        std::fprintf(stderr, "%s mode %zu (start %zu): %s\n", c.label.c_str(), g + 1,
                     groups[g].example + 1, r.mode.reason.c_str());
    }
    if (groups.empty())
      w.row(report::cells_in_order(report::robot_survey_failure_record(id, o.starts, failed),
                                   w.columns()));
  }
  w.finish();
  out.commit();
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
}

std::string mode_text(const ModeResult& m) {
  std::string t = fmt::format("{} {}", mode_name(m.mode), symmetry_name(m.symmetry));
  if (std::isfinite(m.period)) t += fmt::format(" T {:.4f} s", m.period);
  return t;
}

// --noise-ramp lo:hi:N --hold S: the run of --t-end (from the default start,
// --load-state, --ramp-from as usual) is level 0; then sigma takes the N
// values in turn, each held S s with the complete state carried over and the
// mode classified over the second half of the hold. The ramp's noise is the
// stream of --seed from level 1 on, whatever the start's generator was, so
// seeds differ even from one saved state.
void run_noise_ramp(const RobotOptions& o, std::vector<ModelCase>& cases) {
  double transient;
  check_times(o, transient);
  const Format f = o.output.resolve_format();
  if (cases.size() != 1)
    throw InputError("--noise-ramp continues the state of one run: select a single preset");
  if (!o.series.empty() || !o.save_state.empty() || o.lyapunov || o.compare || o.starts > 0)
    throw InputError("--noise-ramp does not combine with --series, --save-state, --lyapunov, "
                     "--compare or --starts");
  if (o.robots != 1) throw InputError("--noise-ramp follows one robot: use --robots 1");
  if (o.quick > 0)
    throw InputError("--noise-ramp carries the state over: use the direct solver (--quick-step 0)");
  const ScanAxis sig = ScanAxis::parse("noise-ramp", o.noise_ramp);
  if (!(sig.lo >= 0 && sig.hi >= 0 && std::isfinite(sig.lo) && std::isfinite(sig.hi)))
    throw InputError(fmt::format("--noise-ramp {}: sigma must be >= 0", o.noise_ramp));
  if (!(std::isfinite(o.hold) && o.hold > 0))
    throw InputError(fmt::format("--hold {} s must be > 0", o.hold));
  const EnvironmentKind env = parse_environment(o.environment);
  const auto& c = cases.front();
  const WorldConfig config = world_config(o, c.params, env);
  StageOptions start;
  start.settle = transient;
  start.measure = o.t_end - transient;
  start.sample = o.sample;
  msd_lags(o, transient, start.tau_min, start.tau_max);
  start.ramp = ramp_of(o);
  start.validate(config.dt);
  StageOptions level;
  level.settle = 0.5 * o.hold;
  level.measure = 0.5 * o.hold;
  level.sample = o.sample;
  try {
    level.validate(config.dt);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--hold {} s: {}", o.hold, e.what()));
  }
  std::optional<WorldSnapshot> loaded;
  if (!o.load_state.empty()) {
    World w(config);
    load_state(w, o.load_state);
    loaded = w.snapshot();
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::noise_level_columns(), o.output.precision);
  const StageResult first = run_stage(config, loaded ? &*loaded : nullptr, start);
  w.row(report::cells_in_order(
      report::noise_level_record(c.label, 0, o.noise, o.seed, first,
                                 first.failure.empty() ? &first.mode : nullptr),
      w.columns()));
  std::string summary;
  if (!first.failure.empty()) {
    summary = fmt::format("{} seed {}: the starting run failed: {}", c.label, o.seed,
                          first.failure);
  } else {
    summary = fmt::format("{} seed {}: starting mode {}; ", c.label, o.seed, mode_text(first.mode));
    WorldSnapshot state = first.end;
    // The ramp's own noise stream: that of a fresh world of this seed.
    state.robots.front().noise_state = World(config).snapshot().robots.front().noise_state;
    std::optional<std::string> lost;
    double last_kept = o.noise;
    for (int k = 0; k < sig.count; ++k) {
      WorldConfig ck = config;
      ck.robots.front().noise_sigma = sig.value(k);
      const StageResult r = run_stage(ck, &state, level);
      w.row(report::cells_in_order(
          report::noise_level_record(c.label, k + 1, sig.value(k), o.seed, r, &first.mode),
          w.columns()));
      if (!r.failure.empty()) {
        if (!lost) lost = fmt::format("the run failed at sigma {}: {}", sig.value(k), r.failure);
        break;
      }
      if (!lost && !same_mode(r.mode, first.mode))
        lost = fmt::format("lost at sigma {} (kept up to {}), becomes {}", sig.value(k), last_kept,
                           mode_text(r.mode));
      if (!lost) last_kept = sig.value(k);
      state = r.end;
    }
    summary += lost ? *lost : fmt::format("kept up to sigma {}", last_kept);
  }
  w.finish();
  out.commit();
  std::fprintf(stderr, "%s\n", summary.c_str());
}

void run_compare(const RobotOptions& o, std::vector<ModelCase>& cases) {
  double transient;
  check_times(o, transient);
  const Format f = o.output.resolve_format();
  if (!o.series.empty()) throw InputError("--series does not apply to --compare");
  if (!o.save_state.empty() || !o.load_state.empty())
    throw InputError("--save-state and --load-state do not apply to --compare");
  (void)steps_in(o.sample, o.dt, "--sample");
  check_run_length(o.t_end, o.dt, o.sample, o.robots);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f,
                {"set", "system", "status", "period_s", "period_jitter", "cycles",
                 "period_ratio", "xt1_amplitude_m", "waveform_correlation", "best_shift_cycles",
                 "waveform_rms_m", "shooting_period_s", "trivial_multiplier_distance"},
                o.output.precision);
  int failed = 0;
  for (const auto& c : cases) {
    const auto iso_series = isolated_targets(c.params, transient, o.t_end, o.sample);
    const Oscillation iso = oscillation(iso_series.t, iso_series.xt);
    // The isolated cycle once more by shooting (the orbit code), with
    // its own check: the trivial Floquet multiplier's distance from 1.
    const IsolatedNetwork net(c.params);
    const AttractorResult cycle = find_attractor(net, net.default_initial_state(), OrbitOptions{});
    const bool shot = cycle.kind == AttractorKind::Cycle;
    auto emit = [&](const std::string& system, const Oscillation& osc) {
      std::vector<Cell> row{c.label, system, "ok", num(osc.period.period),
                            num(osc.period.jitter), std::int64_t{osc.period.cycles}};
      if (!std::isfinite(osc.period.period)) row[2] = "no oscillation";
      row.push_back(num(osc.period.period / iso.period.period));
      row.emplace_back(osc.amplitude);
      if (!osc.cycle[0].empty() && !iso.cycle[0].empty()) {
        const auto m = match_waveforms(iso.cycle, osc.cycle);
        for (double v : {m.correlation, m.shift, m.rms}) row.emplace_back(v);
      }
      row.resize(w.columns().size() - 2);
      if (system == "isolated" && shot) {
        row.emplace_back(cycle.orbit.period);
        row.emplace_back(cycle.floquet.trivial_distance);
      }
      row.resize(w.columns().size());
      w.row(row);
    };
    emit("isolated", iso);
    for (EnvironmentKind env : {EnvironmentKind::Air, EnvironmentKind::Open}) {
      const std::string name = env == EnvironmentKind::Air ? "robot-air" : "robot-ground";
      RobotOptions single = o;
      single.robots = 1;
      World world(world_config(single, c.params, env));
      try {
        const auto rec = run(world, o.t_end, o.sample);
        const auto& tr = rec.tracks.front();
        std::size_t k0 = 0;
        while (k0 < tr.t.size() && tr.t[k0] < transient - 1e-12) ++k0;
        const std::vector<double> t(tr.t.begin() + static_cast<long>(k0), tr.t.end());
        const std::vector<std::array<double, 3>> xt(tr.xt.begin() + static_cast<long>(k0),
                                                    tr.xt.end());
        emit(name, oscillation(t, xt));
      } catch (const NumericalError& e) {
        ++failed;
        std::vector<Cell> row{c.label, name, fmt::format("failed: {}", e.what())};
        row.resize(w.columns().size());
        w.row(row);
      }
    }
  }
  w.finish();
  out.commit();
  if (failed)
    throw NumericalError(fmt::format("{} of {} robot runs failed; see the status column", failed,
                                     2 * cases.size()));
}

}  // namespace

void register_robot(CLI::App& root, const Invocation& /*inv*/) {
  auto o = std::make_shared<RobotOptions>();
  auto* sub = root.add_subcommand(
      "robot", "the closed loop: sphere robots on ODE driven by the STSP network");
  o->model.add_to(*sub, true);
  o->output.add_to(*sub);
  sub->add_option("--t-end", o->t_end, "simulated time [s]")->capture_default_str();
  sub->add_option("--dt", o->dt, "physics and controller step [s]")->capture_default_str();
  sub->add_option("--sample", o->sample,
                  "sampling interval of the series and of the statistics [s] (a multiple of --dt)")
      ->capture_default_str();
  sub->add_option("--transient", o->transient,
                  "time discarded before the statistics [s] (default: a tenth of --t-end; with "
                  "a ramp, the ramp and a tenth of the rest)");
  sub->add_option("--msd-tau-min", o->tau_min,
                  "smallest lag of the MSD fit [s] (default 10, or a 40th of the window if less)");
  sub->add_option("--msd-tau-max", o->tau_max,
                  "largest lag of the MSD fit [s] (default: a quarter of the analysed window)");
  sub->add_option("--series", o->series,
                  "write the time series of the run to this file (- for standard output)");
  sub->add_option("--environment", o->environment,
                  "open (ground), air (no ground, gravity 0), arena (walls), maze (text map)")
      ->capture_default_str();
  sub->add_option("--map", o->map, "maze map file (default: data/maze.txt)");
  sub->add_option("--cell", o->cell, "maze cell size [m]")->capture_default_str();
  sub->add_option("--arena-width", o->arena_width, "arena size along x [m]")
      ->capture_default_str();
  sub->add_option("--arena-height", o->arena_height, "arena size along y [m]")
      ->capture_default_str();
  sub->add_option("--blocks", o->blocks, "movable blocks in the arena")->capture_default_str();
  sub->add_option("--robots", o->robots,
                  "robots in the world (they collide with each other; open ground: 1.5 m apart "
                  "along x, arena: a grid 1 m apart)")
      ->capture_default_str();
  sub->add_option("--gravity", o->gravity, "z component of gravity [m/s^2] (default -9.81; air: 0)");
  sub->add_option("--actuator", o->actuator,
                  "spring (the paper's damped spring) or servo (LPZRobots' clipped PID)")
      ->capture_default_str();
  sub->add_option("--servo-kd", o->servo_kd,
                  "servo D gain relative to the P gain [s] (default sqrt(4 / 120): critical)");
  sub->add_option("--servo-ki", o->servo_ki, "servo I gain relative to the P gain [1/s]")
      ->capture_default_str();
  sub->add_option("--noise", o->noise, "relative sensor noise sigma: x^a (1 + N(0, sigma))")
      ->capture_default_str();
  add_seed_option(*sub, o->seed, "the noise, of the block positions and of the --starts");
  sub->add_option("--controller-step", o->controller_step,
                  "network step over one physics step: rk4 or euler")
      ->capture_default_str();
  sub->add_option("--quick-step", o->quick,
                  "use ODE's iterative solver with this many iterations (0: direct dWorldStep)")
      ->capture_default_str();
  sub->add_option("--world-limit", o->world_limit,
                  "a body farther than this from the origin has left the world [m]")
      ->capture_default_str();
  sub->add_option("--x0", o->x0,
                  "network start x1,x2,x3,u1,u2,u3,phi1,phi2,phi3 (once for all robots or "
                  "once per robot; default: x = 0, u = 1, phi = 0.2, 0.55, 0.9)");
  sub->add_option("--heading", o->heading,
                  "initial rotation of the robot about the vertical [rad] (one value for all "
                  "robots, or a comma-separated value per robot)");
  sub->add_option("--position", o->position,
                  "start x,y [m] (once for all robots or once per robot; default: the "
                  "environment's starts)");
  sub->add_option("--velocity", o->velocity,
                  "initial velocity vx,vy,vz of shell and weights [m/s] (once, or per robot)");
  sub->add_option("--spin", o->spin,
                  "initial angular velocity wx,wy,wz of shell and weights [rad/s] (once, or per "
                  "robot)");
  sub->add_option("--save-state", o->save_state,
                  "write the complete state at the end to this JSON file (one preset)");
  sub->add_option("--load-state", o->load_state,
                  "start from a state written by --save-state; --t-end counts from its time");
  sub->add_flag("--lyapunov", o->lyapunov,
                "the closed loop's largest Lyapunov exponent over the analysed window (Benettin, "
                "two copies of the world; columns lyap_max, lyap_max_se [1/s])");
  sub->add_option("--lyapunov-interval", o->lyapunov_interval,
                  "renormalisation interval of --lyapunov [s] (a multiple of --dt)")
      ->capture_default_str();
  sub->add_option("--lyapunov-d0", o->lyapunov_d0,
                  "separation of the two copies, in the dimensionless norm of docs/robot-modes.md")
      ->capture_default_str();
  sub->add_option("--starts", o->starts,
                  "K > 0: K seeded random starts (network state and heading), one row per "
                  "distinct embodied mode with how many starts reached it and one that does");
  sub->add_option("--threads", o->threads, "threads for --starts (results do not depend on it)")
      ->capture_default_str();
  sub->add_option("--ramp-from", o->ramp_from,
                  "W0,Z0: start at (w0, z0) = (W0, Z0) and move linearly to the set's values "
                  "over --ramp-time, then measure (the default transient starts after it)");
  sub->add_option("--ramp-time", o->ramp_time, "duration of the --ramp-from ramp [s]");
  sub->add_option("--noise-ramp", o->noise_ramp,
                  "lo:hi:N: after the run of --t-end, raise sigma through N levels, each held "
                  "--hold s with the state carried over; one row per level, the critical sigma "
                  "on stderr");
  sub->add_option("--hold", o->hold,
                  "time each --noise-ramp level is held [s]; its second half is classified")
      ->capture_default_str();
  sub->add_flag("--explain", o->explain, "print each row's mode with the numbers behind it");
  sub->add_flag("--compare", o->compare,
                "isolated network vs robot in air vs robot on the ground: periods, waveforms");
  sub->callback([o] {
    auto cases = o->model.resolve(true);
    if (o->model.model != "stsp")
      throw InputError(fmt::format("the robot is driven by the stsp model, not '{}'",
                                   o->model.model));
    if (o->starts < 0) throw InputError(fmt::format("--starts {} must be >= 1", o->starts));
    if (o->threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", o->threads));
    if (!o->noise_ramp.empty()) run_noise_ramp(*o, cases);
    else if (o->compare) run_compare(*o, cases);
    else if (o->starts > 0) run_starts(*o, cases);
    else run_summary(*o, cases);
  });
}

}  // namespace stsp::cli
