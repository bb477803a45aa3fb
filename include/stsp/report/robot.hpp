#pragma once
// Records of `stsp robot`: the summary of each robot of a run (distance,
// speed, MSD exponent and transport, weight period, the run's bound checks)
// and the state of every robot at a sample of the time series.
#include <string>
#include <vector>

#include "stsp/model/stsp_network.hpp"
#include "stsp/pipeline/compare.hpp"
#include "stsp/report/record.hpp"
#include "stsp/robot/continuation.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/mode.hpp"
#include "stsp/robot/noise_ramp.hpp"
#include "stsp/robot/starts.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::report {

// What ran: the set and its network, the paper's mode for it, the world.
struct RobotRunId {
  std::string set;
  StspParameters params;
  std::string paper_mode;  // the preset's ground mode; empty for custom parameters
  std::string environment, actuator;
};

// The paper's transport for its mode names: loops (tori) and circles stay
// bounded, snakes move ballistically, chaos diffuses; "" for other names.
std::string paper_transport(const std::string& mode);
// From the fitted MSD exponent: d² ~ τ² ballistic, τ diffusive, τ⁰ bounded,
// with the thresholds halfway between; "at rest" when the robot hardly moved.
std::string transport(const robot::RunSummary& s);

// Robot `robot` (from 1) of a run that completed: its summary, its bound
// checks, its embodied mode with the evidence and, when it was measured, the
// closed loop's largest Lyapunov exponent.
Record robot_summary_record(const RobotRunId& id, int robot, const robot::RunSummary& s,
                            const robot::RunRecord& run, long solver_messages,
                            const robot::ModeResult& mode,
                            const robot::ClosedLoopLyapunovResult* lyapunov = nullptr);
// A run that failed: its status says why.
Record robot_failure_record(const RobotRunId& id, const std::string& why);
// The columns of both, in order.
std::vector<std::string> robot_summary_columns();

// The mode and its evidence (mode, weight_symmetry, mode_period_s, the
// section's returns, the rigid motion per period, per weight its mean,
// amplitude, period and up-time, the weights' shifts).
Record robot_mode_record(const robot::ModeResult& m);
// lyap_max, lyap_max_se, lyap_reduction (empty cells without a result).
Record robot_lyapunov_record(const robot::ClosedLoopLyapunovResult* r);

// One distinct embodied mode of a `--starts` survey: how many of the starts
// reached it, the first start that did (number `start`, to repeat with --x0
// and --heading), its mode and transport; `index` and `start` count from 1.
Record robot_mode_group_record(const RobotRunId& id, int index, int start,
                               const robot::SurveyRun& example, int count, int starts,
                               int failed);
// A set none of whose starts completed.
Record robot_survey_failure_record(const RobotRunId& id, int starts, int failed);
std::vector<std::string> robot_mode_group_columns();

// A grid point of `stsp robot-scan`: w0, z0, then per sweep its status,
// start, mode, weight symmetry, mode period, mean speed, MSD exponent and,
// with `lyapunov`, lyap_max and lyap_max_se. One sweep: plain names; both:
// hysteresis, then the names with _up and _down.
Record robot_scan_record(const robot::RobotScanPoint& p, robot::SweepDirection d, bool lyapunov);
std::vector<std::string> robot_scan_columns(robot::SweepDirection d, bool lyapunov);
// Those of the columns that hold text (the row file checks the others parse).
std::vector<std::string> robot_scan_text_columns(robot::SweepDirection d);

// One level of a noise ramp: its number, sigma and seed, the stage's status,
// mode, weight symmetry, period, mean speed, MSD exponent, and whether the
// mode is the starting run's (`start`: the mode of level 0).
Record noise_level_record(const std::string& set, int level, double sigma, std::uint64_t seed,
                          const robot::StageResult& r, const robot::ModeResult* start);
std::vector<std::string> noise_level_columns();
// Every level of a ramp, level 0 first (sigma of level k >= 1: the ramp's).
std::vector<Record> noise_ramp_records(const std::string& set, std::uint64_t seed,
                                       const robot::NoiseRampResult& r);
// "circle Z3 T 4.3970 s": a mode's name, weight symmetry and period (if any).
std::string mode_text(const robot::ModeResult& m);
// The ramp in one line: the starting mode and the sigma up to which it was
// kept, or where it was lost (and to what) or the run failed.
std::string noise_ramp_summary(const std::string& set, std::uint64_t seed,
                               const robot::NoiseRampResult& r);

// `stsp robot --compare`: a row per system of `c` (set, system, status, the
// period with its jitter and cycles, the ratio to the isolated period, the
// amplitude of x^t_1, the waveform match and, for the isolated network, the
// shooting period and |mu_trivial - 1|), in the order of comparison_columns().
std::vector<std::vector<Cell>> comparison_rows(const std::string& set,
                                               const EmbodimentComparison& c);
std::vector<std::string> comparison_columns();

// Robot i (from 0) of the world now: time, pose, velocities, the weights'
// positions and targets, the network's state.
Record robot_sample_record(const robot::World& world, int i);
std::vector<std::string> robot_sample_columns();

}  // namespace stsp::report
