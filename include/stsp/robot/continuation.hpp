#pragma once
// Adiabatic continuation of the closed loop, the paper's way to map where a
// mode is stable: a World's complete final state becomes the start of the
// next stage, in which only a parameter changed (the network's (w0, z0) in a
// robot scan, the sensor noise σ in a noise ramp). A stage is a settle time
// followed by a measure window in which the mode is classified.
//
// A stage restores the snapshot into a fresh World of the stage's
// configuration, so its result is a function of (snapshot, configuration)
// alone: `stsp robot --load-state` of the neighbour's saved state, with the
// same ramp, reproduces it bit for bit. The robot scan walks each line of
// constant w0 along z0 (upwards, downwards, or both ways) and is a line
// function of the scan engine (stsp/scan/engine.hpp): lines are independent,
// points within a line sequential.
#include <optional>
#include <string>
#include <vector>

#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/mode.hpp"
#include "stsp/robot/summary.hpp"
#include "stsp/scan/engine.hpp"

namespace stsp::robot {

struct StageOptions {
  double settle = 100, measure = 100;  // [s]
  double sample = 0.01;                // track interval [s], a multiple of dt
  // Moves (w0, z0) from the ramp's values to the configuration's over its
  // duration, from the start of the stage (its `start` is relative to it).
  std::optional<ParameterRamp> ramp;
  // The closed loop's largest exponent over the measure window.
  std::optional<ClosedLoopLyapunovOptions> lyapunov;
  // MSD lags [s]; negative: min(10, measure / 40) and measure / 4.
  double tau_min = -1, tau_max = -1;
  // Throws InputError naming the bad value (times, sample, ramp, lags).
  void validate(double dt) const;
};

struct StageResult {
  std::string failure;  // non-empty: NumericalError's message, nothing else is set
  double start_time = 0;  // world time at the start of the stage [s]
  ModeResult mode;      // robot 1, over the measure window
  RunSummary summary;
  std::optional<ClosedLoopLyapunovResult> lyapunov;
  WorldSnapshot end;    // the complete final state
};

// Runs a World of `config` from `from` (a snapshot of a World of the same
// layout; nullptr: the configuration's own start) for settle + measure.
// Throws InputError for a snapshot that does not fit `config`.
StageResult run_stage(const WorldConfig& config, const WorldSnapshot* from,
                      const StageOptions& options);

enum class SweepDirection { Up, Down, Both };
SweepDirection parse_sweep_direction(const std::string& name);  // up, down, both
std::string sweep_direction_name(SweepDirection d);

struct RobotScanOptions {
  StageOptions stage;       // its ramp is set per point
  double ramp_time = 10;    // [s] from the neighbour's (w0, z0); 0: a jump
  SweepDirection direction = SweepDirection::Up;
  void validate(double dt) const;
};

// One sweep's result at a grid point.
struct SweepCell {
  StageResult result;
  int from = -1;  // grid index of the neighbour whose final state it continued; -1: default start
};

struct RobotScanPoint {
  int index = 0;  // grid index: line * line_length + position
  double w0 = 0, z0 = 0;
  std::optional<SweepCell> up, down;  // the sweeps that ran
};

class RobotScan {
 public:
  // `base`: the world of every point (robot 1's network gives every
  // parameter but w0 and z0); lines are the values of w0, positions those of z0.
  RobotScan(WorldConfig base, ScanAxis w0, ScanAxis z0, RobotScanOptions options);
  int lines() const { return w0_.count; }
  int line_length() const { return z0_.count; }
  const RobotScanOptions& options() const { return o_; }
  // The points of line l in increasing z0; each sweep starts from the
  // default start at its first point, and after a failed point again.
  std::vector<RobotScanPoint> line(int l) const;
  // Everything that determines the rows, for the row file's header.
  std::string definition() const;
  // The configuration of grid point (l, k).
  WorldConfig config_at(int l, int k) const;

 private:
  SweepCell point(int l, int k, const SweepCell* previous, int previous_k) const;
  WorldConfig base_;
  ScanAxis w0_, z0_;
  RobotScanOptions o_;
};

// Whether two sweeps reached different modes at a point (same_mode of
// stsp/robot/starts.hpp); nullopt unless both completed.
std::optional<bool> hysteresis(const RobotScanPoint& p);

}  // namespace stsp::robot
