#pragma once
// The options of `stsp robot-scan` and the scan they define.
#include <string>
#include <vector>

#include "cli_scan.hpp"
#include "stsp/robot/continuation.hpp"

namespace stsp::cli {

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

void add_robot_scan_options(CLI::App& sub, RobotScanCliOptions& o);
// The scan of the options, every value checked (InputError naming the flag).
robot::RobotScan robot_scan_of(const RobotScanCliOptions& o);

}  // namespace stsp::cli
