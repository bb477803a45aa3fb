// `stsp robot`: the closed loop, sphere robots on ODE driven by the STSP
// network. A summary row per preset (distance, speed, bounding box, MSD
// exponent, weight period), optionally the time series of one run, or
// (--compare) the isolated network next to the robot in air and on the ground.
#include <cmath>
#include <fmt/format.h>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/report/robot.hpp"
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
  double transient = -1.0;  // negative: a tenth of t_end
  double tau_min = -1.0, tau_max = -1.0;  // negative: the defaults below
  std::string series, environment = "open", map, actuator = "spring", controller_step = "rk4";
  double cell = 1.0, arena_width = 6.0, arena_height = 6.0, noise = 0.0, servo_kd = -1.0,
         servo_ki = 0.0;
  std::optional<double> gravity;
  int blocks = 0, robots = 1, quick = 0;
  double world_limit = 1e4;
  std::uint64_t seed = 1;
  bool compare = false;
};

Cell num(double v) { return std::isfinite(v) ? Cell(v) : Cell(); }

WorldConfig world_config(const RobotOptions& o, const StspParameters& p, EnvironmentKind env) {
  WorldConfig c;
  c.dt = o.dt;
  c.actuator = parse_actuator(o.actuator);
  c.controller_step = parse_controller_step(o.controller_step);
  c.servo.kd = o.servo_kd;
  c.servo.ki = o.servo_ki;
  c.seed = o.seed;
  c.quick_iterations = o.quick;
  c.world_limit = o.world_limit;
  switch (env) {
    case EnvironmentKind::Open: c.layout = open_layout(true); break;
    case EnvironmentKind::Air:
      c.layout = open_layout(false);
      c.gravity = 0.0;
      break;
    case EnvironmentKind::Arena:
      c.layout = arena_layout(o.arena_width, o.arena_height, o.blocks, o.seed);
      break;
    case EnvironmentKind::Maze:
      c.layout = load_maze(o.map.empty() ? default_maze_path() : std::filesystem::path(o.map),
                           o.cell);
      break;
  }
  if (o.gravity) c.gravity = *o.gravity;
  if (o.robots < 1) throw InputError(fmt::format("--robots {} must be >= 1", o.robots));
  RobotConfig r;
  r.network = p;
  r.noise_sigma = o.noise;
  c.robots.assign(static_cast<std::size_t>(o.robots), r);
  c.validate();
  return c;
}

void check_times(const RobotOptions& o, double& transient) {
  if (!(std::isfinite(o.t_end) && o.t_end > 0))
    throw InputError(fmt::format("--t-end {} must be > 0 s", o.t_end));
  transient = o.transient < 0 ? 0.1 * o.t_end : o.transient;
  if (!(transient < o.t_end))
    throw InputError(
        fmt::format("--transient {} s must be shorter than --t-end {} s", transient, o.t_end));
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
  const auto is_stdout = [](const std::string& p) { return p.empty() || p == "-"; };
  if (o.series == "-" && is_stdout(o.output.output))
    throw InputError("--series - and the summary would both go to stdout: give --output FILE");
  // Every configuration is checked before anything runs or is written.
  std::vector<WorldConfig> configs;
  for (const auto& c : cases) configs.push_back(world_config(o, c.params, env));
  (void)steps_in(o.sample, o.dt, "--sample");
  const double window = o.t_end - transient;
  const double tau_min = o.tau_min < 0 ? std::min(10.0, window / 40.0) : o.tau_min;
  const double tau_max = o.tau_max < 0 ? 0.25 * window : o.tau_max;
  if (!(tau_min > 0 && tau_max > tau_min && tau_max <= 0.5 * window))
    throw InputError(fmt::format(
        "MSD lags --msd-tau-min {} s and --msd-tau-max {} s must satisfy 0 < min < max <= "
        "half the analysed window ({} s)",
        tau_min, tau_max, 0.5 * window));

  std::unique_ptr<OutputFile> series_file;
  std::unique_ptr<TableWriter> series;
  if (!o.series.empty()) {
    series_file = std::make_unique<OutputFile>(o.series);
    series = std::make_unique<TableWriter>(series_file->stream(), f,
                                           report::robot_sample_columns(), o.output.precision);
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::robot_summary_columns(), o.output.precision);
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                o.environment, o.actuator};
    World world(configs[ci]);
    RunRecord rec;
    try {
      rec = run(world, o.t_end, o.sample, series ? o.sample : 0.0,
                [&](const World& wd) { series_rows(*series, wd, series->columns()); });
    } catch (const NumericalError& e) {
      if (series) throw;  // a single run: fail as a whole, nothing written
      w.row(report::cells_in_order(report::robot_failure_record(id, e.what()), w.columns()));
      continue;
    }
    for (std::size_t r = 0; r < rec.tracks.size(); ++r) {
      const auto s = summarise(rec.tracks[r], transient, tau_min, tau_max);
      w.row(report::cells_in_order(
          report::robot_summary_record(id, static_cast<int>(r + 1), s, rec, world.solver_messages()),
          w.columns()));
    }
  }
  w.finish();
  if (series) {
    series->finish();
    series_file->commit();
  }
  out.commit();
}

void run_compare(const RobotOptions& o, std::vector<ModelCase>& cases) {
  double transient;
  check_times(o, transient);
  const Format f = o.output.resolve_format();
  if (!o.series.empty()) throw InputError("--series does not apply to --compare");
  (void)steps_in(o.sample, o.dt, "--sample");
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f,
                {"set", "system", "status", "period_s", "period_jitter", "cycles",
                 "period_ratio", "xt1_amplitude_m", "waveform_correlation", "best_shift_cycles",
                 "waveform_rms_m", "shooting_period_s", "trivial_multiplier_distance"},
                o.output.precision);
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
        std::vector<Cell> row{c.label, name, fmt::format("failed: {}", e.what())};
        row.resize(w.columns().size());
        w.row(row);
      }
    }
  }
  w.finish();
  out.commit();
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
                  "time discarded before the statistics [s] (default: a tenth of --t-end)");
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
  sub->add_option("--robots", o->robots, "robots in the world (they collide with each other)")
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
  add_seed_option(*sub, o->seed, "the noise and of the block positions");
  sub->add_option("--controller-step", o->controller_step,
                  "network step over one physics step: rk4 or euler")
      ->capture_default_str();
  sub->add_option("--quick-step", o->quick,
                  "use ODE's iterative solver with this many iterations (0: direct dWorldStep)")
      ->capture_default_str();
  sub->add_option("--world-limit", o->world_limit,
                  "a body farther than this from the origin has left the world [m]")
      ->capture_default_str();
  sub->add_flag("--compare", o->compare,
                "isolated network vs robot in air vs robot on the ground: periods, waveforms");
  sub->callback([o] {
    auto cases = o->model.resolve(true);
    if (o->model.model != "stsp")
      throw InputError(fmt::format("the robot is driven by the stsp model, not '{}'",
                                   o->model.model));
    if (o->compare) run_compare(*o, cases);
    else run_summary(*o, cases);
  });
}

}  // namespace stsp::cli
