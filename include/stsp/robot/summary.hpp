#pragma once
// Running a World and reducing its output to the numbers the paper talks
// about: distance, speed, the mean squared displacement d²(τ) and its
// exponent (2 ballistic, 1 diffusive, 0 bounded), the weights' dominant
// period, and the comparison of waveforms with the isolated network.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stsp/robot/world.hpp"
#include "stsp/signal/msd.hpp"
#include "stsp/signal/period.hpp"
#include "stsp/signal/waveform.hpp"

namespace stsp::robot {

// Samples of one robot at a fixed interval.
struct Track {
  double interval = 0;
  std::vector<double> t, path;  // path: path length travelled since t = 0
  std::vector<std::array<double, 2>> xy;
  std::vector<std::array<double, 3>> xa, xt;
  std::vector<std::array<double, 9>> network;  // x_1..3, u_1..3, phi_1..3
  // Largest values at the samples: checks that stay bounded.
  double max_slider_error = 0, max_kinetic_energy = 0;  // [m], [J] of this robot
};

// Number of steps of length dt in `interval`; throws InputError naming `what`
// unless the interval is a positive whole multiple of dt.
long steps_in(double interval, double dt, const std::string& what);

// The limits of one run of `duration` seconds (core/limits.hpp): physics
// steps of length dt, and track samples every track_interval over all robots.
// Throws InputError naming the value and the limit.
void check_run_length(double duration, double dt, double track_interval, int robots);

struct RunRecord {
  std::vector<Track> tracks;  // one per robot
  // Largest values seen at the track samples, the whole world's.
  double max_slider_error = 0, max_kinetic_energy = 0;
};

// The paper's way to reach a mode at a parameter point: start elsewhere and
// move (w0, z0) of every robot's network linearly from `from` at world time
// `start` to the values of the world's configuration at `start + duration`,
// where they stay.
struct ParameterRamp {
  double w0_from = 0, z0_from = 0;
  double start = 0, duration = 0;  // [s]
  void validate() const;           // throws InputError naming the bad value
  // (w0, z0) at time t for the target `to`.
  std::array<double, 2> at(double t, double w0_to, double z0_to) const;
};

struct RunOptions {
  double track_interval = 0.01;  // [s], a multiple of the step
  double sample_interval = 0;    // [s], 0: no on_sample calls
  std::function<void(const World&)> on_sample;
  std::optional<ParameterRamp> ramp;
  std::function<void(const World&)> after_step;  // after every step (a Lyapunov copy)
  // Called at every track sample with the share of the run done, in [0, 1].
  std::function<void(double)> progress;
};

// Steps `world` until t_end, recording one Track per robot every
// `track_interval` and calling `on_sample` every `sample_interval` (0: never),
// both at the current time first; a ramp sets the network parameters before
// every step. NumericalError from a step propagates.
RunRecord run(World& world, double t_end, const RunOptions& options);
RunRecord run(World& world, double t_end, double track_interval, double sample_interval = 0,
              const std::function<void(const World&)>& on_sample = {});

// The isolated network (x^a = x^t) from its default start, its targets
// x^t_i sampled every `interval` on [transient, t_end] (CVODES BDF, tight
// tolerances), for comparison with the robot's.
struct TargetSeries {
  std::vector<double> t;
  std::vector<std::array<double, 3>> xt;
};
TargetSeries isolated_targets(const StspParameters& p, double transient, double t_end,
                              double interval);

struct RunSummary {
  double window = 0;          // analysed time [s]
  double distance = 0;        // path length in the window [m]
  double mean_speed = 0;      // distance / window [m/s]
  double displacement = 0;    // |r(end) - r(start of window)| [m]
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  signal::MsdFit msd;
  double spectral_period = 0;  // dominant period of x^a [s]
  signal::PeriodEstimate weight_period;  // crossings of x^a_1
};

// Statistics of the part of `track` after `transient`.
RunSummary summarise(const Track& track, double transient, double tau_min, double tau_max);

}  // namespace stsp::robot
