#pragma once
// The options of `stsp robot` and their translation into the library's
// configurations, each checked with a message naming the flag.
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "stsp/robot/environment.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::cli {

struct RobotOptions {
  ModelOptions model;
  OutputOptions output;
  ProgressOptions progress;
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

void add_robot_options(CLI::App& sub, RobotOptions& o);

// What the summary and the start survey check first, in this order.
struct RobotRunBasics {
  double transient = 0;  // transient_of
  robot::EnvironmentKind environment = robot::EnvironmentKind::Open;
  Format format = Format::Table;
};
RobotRunBasics basics_of(const RobotOptions& o);

// The ramp of --ramp-from and --ramp-time, starting with the run.
std::optional<robot::ParameterRamp> ramp_of(const RobotOptions& o);
// The world of one set in environment `env`, with the starts of --x0,
// --position, --velocity, --spin and --heading.
robot::WorldConfig world_config(const RobotOptions& o, const StspParameters& p,
                                robot::EnvironmentKind env);
// The transient: --transient, or a tenth of the run after the ramp; the
// analysed window never includes the ramp.
double transient_of(const RobotOptions& o);
// The MSD lags, defaults from the analysed window.
void msd_lags(const RobotOptions& o, double transient, double& tau_min, double& tau_max);
// The run of --t-end after `transient`: --sample against --dt, the run's
// length against the limits, the MSD lags, the ramp and --lyapunov.
robot::MeasureOptions measure_options(const RobotOptions& o, double transient);
// The options of --lyapunov, checked; none without it.
std::optional<robot::ClosedLoopLyapunovOptions> lyapunov_of(const RobotOptions& o);
// --series, --save-state, --load-state and --lyapunov against each other and
// the number of sets, for the summary run.
void check_summary_options(const RobotOptions& o, std::size_t cases);

// The modes of `stsp robot` besides the summary (cmd_robot_modes.cpp).
void run_robot_starts(const RobotOptions& o, std::vector<ModelCase>& cases);
void run_robot_noise_ramp(const RobotOptions& o, std::vector<ModelCase>& cases);
void run_robot_compare(const RobotOptions& o, std::vector<ModelCase>& cases);

}  // namespace stsp::cli
