// `stsp robot-scan`: the robot's phase diagram on a (w0, z0) grid by
// adiabatic continuation: every line of constant w0 walked along z0, each
// point from its neighbour's final world, on the scan engine of `stsp scan`
// (threads, shards, --resume, --merge, the row file).
#include <fmt/format.h>

#include <cstdio>

#include "cli_scan.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/continuation.hpp"

namespace stsp::cli {

namespace {

using namespace stsp::robot;

struct RobotScanCliOptions {
  std::string w0 = "150:300:16", z0 = "300:700:16";
  double umax = 1.0;
  std::vector<std::string> set;
  double settle = 100, measure = 100, ramp_time = 10, dt = 0.001, sample = 0.01, noise = 0;
  std::string direction = "up", actuator = "spring";
  bool lyapunov = false;
  double lyapunov_interval = 1.0, lyapunov_d0 = 1e-7;
  std::uint64_t seed = 1;
  ScanFileOptions file;
};

void run_robot_scan(const RobotScanCliOptions& o, const Invocation& inv) {
  if (merge_if_asked(o.file)) return;
  StspParameters p;
  p.set("umax", o.umax);
  for (const auto& [name, v] : parse_sets(o.set)) {
    if (name == "w0" || name == "z0")
      throw InputError(fmt::format("--set {}: {} is a scan axis, use --{}", name, name, name));
    p.set(name, v);
  }
  p.validate();
  WorldConfig c;
  c.dt = o.dt;
  c.actuator = parse_actuator(o.actuator);
  c.seed = o.seed;
  c.layout = open_layout(true);
  c.robots.front().network = p;
  c.robots.front().noise_sigma = o.noise;
  c.validate();
  RobotScanOptions so;
  so.stage.settle = o.settle;
  so.stage.measure = o.measure;
  so.stage.sample = o.sample;
  so.ramp_time = o.ramp_time;
  so.direction = parse_sweep_direction(o.direction);
  if (o.lyapunov) {
    ClosedLoopLyapunovOptions lo;
    lo.interval = o.lyapunov_interval;
    lo.d0 = o.lyapunov_d0;
    so.stage.lyapunov = lo;
  }
  const RobotScan scan(c, ScanAxis::parse("w0", o.w0), ScanAxis::parse("z0", o.z0), so);

  ScanRun run;
  run.definition = scan.definition();
  run.columns = report::robot_scan_columns(so.direction, o.lyapunov);
  run.text_columns = report::robot_scan_text_columns(so.direction);
  run.lines = scan.lines();
  run.line_length = scan.line_length();
  report::Metadata meta{inv.command_line, {}};
  const auto columns = run.columns;
  const auto direction = so.direction;
  const bool lyap = o.lyapunov;
  run_scan_file(o.file, std::move(run), [&](int l) {
    std::vector<std::vector<Cell>> rows;
    for (const auto& pt : scan.line(l))
      rows.push_back(report::cells_in_order(report::robot_scan_record(pt, direction, lyap),
                                            columns));
    return rows;
  }, meta);
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
}

}  // namespace

void register_robot_scan(CLI::App& root, const Invocation& inv) {
  auto o = std::make_shared<RobotScanCliOptions>();
  auto* sub = root.add_subcommand(
      "robot-scan",
      "the robot's phase diagram on a (w0, z0) grid by adiabatic continuation along z0 (CSV rows, "
      "resumable)");
  sub->add_option("--w0", o->w0, "w0 grid lo:hi:count (or one value): one line per value")
      ->capture_default_str();
  sub->add_option("--z0", o->z0, "z0 grid lo:hi:count (or one value): the points of a line")
      ->capture_default_str();
  sub->add_option("--umax", o->umax, "maximal Ca level U_max")->capture_default_str();
  sub->add_option("--set", o->set, "name=value for another STSP parameter (repeatable)");
  sub->add_option("--settle", o->settle,
                  "time each point runs before its measure window [s] (includes the ramp)")
      ->capture_default_str();
  sub->add_option("--measure", o->measure, "window the mode is classified over [s]")
      ->capture_default_str();
  sub->add_option("--ramp-time", o->ramp_time,
                  "linear ramp of (w0, z0) from the neighbour's values at the start of each "
                  "continued point [s] (0: a jump; at most --settle)")
      ->capture_default_str();
  sub->add_option("--direction", o->direction,
                  "walk each line up (increasing z0), down, or both (two sweeps, hysteresis "
                  "marked)")
      ->capture_default_str();
  sub->add_option("--dt", o->dt, "physics and controller step [s]")->capture_default_str();
  sub->add_option("--sample", o->sample, "track interval of the classifier [s] (a multiple of --dt)")
      ->capture_default_str();
  sub->add_option("--actuator", o->actuator, "spring or servo")->capture_default_str();
  sub->add_option("--noise", o->noise, "relative sensor noise sigma")->capture_default_str();
  add_seed_option(*sub, o->seed, "the sensor noise");
  sub->add_flag("--lyapunov", o->lyapunov,
                "also the closed loop's largest Lyapunov exponent over each measure window "
                "(doubles the cost)");
  sub->add_option("--lyapunov-interval", o->lyapunov_interval,
                  "renormalisation interval of --lyapunov [s]")
      ->capture_default_str();
  sub->add_option("--lyapunov-d0", o->lyapunov_d0, "separation of the two copies")
      ->capture_default_str();
  o->file.add_to(*sub);
  sub->callback([o, &inv] { run_robot_scan(*o, inv); });
}

}  // namespace stsp::cli
