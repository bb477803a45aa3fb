#pragma once
// Coexisting embodied modes: one parameter point run from many starts (the
// network state and the robot's heading), each run named by the mode
// classifier, the runs grouped into distinct modes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/mode.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::robot {

struct RobotStart {
  Vec network;         // x, u, phi (9)
  double heading = 0;  // [rad]
};

// `count` starts from `seed`: the network uniformly in the box that contains
// every attractor of the isolated network (random_initial_states), the
// heading uniformly in [0, 2π) from a second stream of the same generator.
// The same seed gives the same starts on every platform.
std::vector<RobotStart> random_robot_starts(const StspParameters& p, int count,
                                            std::uint64_t seed);

// "x1,...,phi3" with every digit needed to read back the same doubles.
std::string start_text(const Vec& network);

// Every run's window, MSD lags, ramp and Lyapunov option (measure.hpp); its
// series and every_robot are not used: a survey measures robot 1 of each run.
struct SurveyOptions : MeasureOptions {
  int threads = 1;
};

struct SurveyRun {
  RobotStart start;
  ModeResult mode;
  RunSummary summary;
  std::optional<ClosedLoopLyapunovResult> lyapunov;
  std::string failure;  // non-empty: the run failed (NumericalError's message)
};

// Runs `config` (its first robot gets each start in turn) from every start.
// The runs are independent: results, in the order of `starts`, do not depend
// on the number of threads.
std::vector<SurveyRun> survey_starts(const WorldConfig& config,
                                     const std::vector<RobotStart>& starts,
                                     const SurveyOptions& options);

// Two runs reach the same embodied mode when they have the same name and, if
// periodic, the same weight symmetry (which does not depend on which weight
// is which) and periods within `period_tolerance` (relative): the period of
// one mode from different starts agrees to the section's precision, so 1 %
// only separates genuinely different cycles. Circles in either sense, snakes
// in any direction are one mode (the ground's symmetries). Modes without a
// period are told apart by name only: their weights' symmetry is a window
// average of an irregular motion.
bool same_mode(const ModeResult& a, const ModeResult& b, double period_tolerance = 0.01);

struct ModeGroup {
  std::size_t example = 0;  // index of the first run that reached it
  int count = 0;            // runs that reached it
};
// Distinct modes among the runs that did not fail, the most frequent first
// (ties: in order of first appearance).
std::vector<ModeGroup> distinct_modes(const std::vector<SurveyRun>& runs,
                                      double period_tolerance = 0.01);

}  // namespace stsp::robot
