#pragma once
// One measured run of the closed loop: a World stepped from its current time
// through a transient and an analysed window, with an optional second copy
// for the largest Lyapunov exponent, each robot's track summarised and its
// embodied mode classified over the window. The building block of `stsp
// robot`, of the start survey, of continuation stages and of noise ramps.
#include <functional>
#include <optional>
#include <vector>

#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/mode.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::robot {

struct MeasureOptions {
  // From the world's time at the start of the run [s]: the window is
  // [transient, t_end].
  double transient = 60, t_end = 600;
  double sample = 0.01;                // track interval [s], a multiple of dt
  double tau_min = 10, tau_max = 135;  // MSD lags [s]
  // Its start counts from the start of the run.
  std::optional<ParameterRamp> ramp;
  // The closed loop's largest exponent over the window (its start is set to
  // the window's).
  std::optional<ClosedLoopLyapunovOptions> lyapunov;
  // Called every series_interval (0: never), e.g. to write a time series.
  double series_interval = 0;
  std::function<void(const World&)> on_sample;
  // The share of the run done, in [0, 1], now and then (RunOptions::progress).
  std::function<void(double)> progress;
  // Every robot summarised and classified; false: robot 1 only.
  bool every_robot = false;
};

struct MeasuredRun {
  RunRecord record;
  std::vector<RunSummary> summaries;  // per robot measured, in order
  std::vector<ModeResult> modes;      // likewise; with a finite Lyapunov estimate as evidence
  std::optional<ClosedLoopLyapunovResult> lyapunov;
};

// Runs `world`, a World of configuration `config` (for the mode classifier's
// context), for t_end from its current time. NumericalError from a step, from
// the Lyapunov copy or from the analysis propagates; the world is then left
// where the failure stopped it.
MeasuredRun measure_run(World& world, const WorldConfig& config, const MeasureOptions& options);

}  // namespace stsp::robot
