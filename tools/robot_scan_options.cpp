#include "robot_scan_options.hpp"

#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"

namespace stsp::cli {

using namespace stsp::robot;

RobotScan robot_scan_of(const RobotScanCliOptions& o) {
  StspParameters p;
  p.set("umax", o.umax);
  for (const auto& [name, v] : parse_assignments(o.set, "--set")) {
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
  return RobotScan(c, ScanAxis::parse("w0", o.w0), ScanAxis::parse("z0", o.z0), so);
}

void add_robot_scan_options(CLI::App& sub, RobotScanCliOptions& o) {
  sub.add_option("--w0", o.w0, "w0 grid lo:hi:count (or one value): one line per value")
      ->capture_default_str();
  sub.add_option("--z0", o.z0, "z0 grid lo:hi:count (or one value): the points of a line")
      ->capture_default_str();
  sub.add_option("--umax", o.umax, "maximal Ca level U_max")->capture_default_str();
  sub.add_option("--set", o.set, "name=value for another STSP parameter (repeatable)");
  sub.add_option("--settle", o.settle,
                 "time each point runs before its measure window [s] (includes the ramp)")
      ->capture_default_str();
  sub.add_option("--measure", o.measure, "window the mode is classified over [s]")
      ->capture_default_str();
  sub.add_option("--ramp-time", o.ramp_time,
                 "linear ramp of (w0, z0) from the neighbour's values at the start of each "
                 "continued point [s] (0: a jump; at most --settle)")
      ->capture_default_str();
  sub.add_option("--direction", o.direction,
                 "walk each line up (increasing z0), down, or both (two sweeps, hysteresis "
                 "marked)")
      ->capture_default_str();
  sub.add_option("--dt", o.dt, "physics and controller step [s]")->capture_default_str();
  sub.add_option("--sample", o.sample, "track interval of the classifier [s] (a multiple of --dt)")
      ->capture_default_str();
  sub.add_option("--actuator", o.actuator, "spring or servo")->capture_default_str();
  sub.add_option("--noise", o.noise, "relative sensor noise sigma")->capture_default_str();
  add_seed_option(sub, o.seed, "the sensor noise");
  sub.add_flag("--lyapunov", o.lyapunov,
               "also the closed loop's largest Lyapunov exponent over each measure window "
               "(doubles the cost)");
  sub.add_option("--lyapunov-interval", o.lyapunov_interval,
                 "renormalisation interval of --lyapunov [s]")
      ->capture_default_str();
  sub.add_option("--lyapunov-d0", o.lyapunov_d0, "separation of the two copies")
      ->capture_default_str();
  o.file.add_to(sub);
}

}  // namespace stsp::cli
