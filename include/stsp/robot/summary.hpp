#pragma once
// Running a World and reducing its output to the numbers the paper talks
// about: distance, speed, the mean squared displacement d²(τ) and its
// exponent (2 ballistic, 1 diffusive, 0 bounded), the weights' dominant
// period, and the comparison of waveforms with the isolated network.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "stsp/robot/world.hpp"

namespace stsp::robot {

// Samples of one robot at a fixed interval.
struct Track {
  double interval = 0;
  std::vector<double> t, path;  // path: path length travelled since t = 0
  std::vector<std::array<double, 2>> xy;
  std::vector<std::array<double, 3>> xa, xt;
};

// Number of steps of length dt in `interval`; throws InputError naming `what`
// unless the interval is a positive whole multiple of dt.
long steps_in(double interval, double dt, const std::string& what);

struct RunRecord {
  std::vector<Track> tracks;  // one per robot
  // Largest values seen at the track samples: checks that stay bounded.
  double max_slider_error = 0, max_kinetic_energy = 0;
};

// Steps `world` until t_end, recording one Track per robot every
// `track_interval` and calling `on_sample` every `sample_interval` (0: never),
// both at the current time first. NumericalError from a step propagates.
RunRecord run(World& world, double t_end, double track_interval, double sample_interval = 0,
              const std::function<void(const World&)>& on_sample = {});

struct MsdFit {
  double tau_min = 0, tau_max = 0;  // lag range of the fit [s]
  double exponent = 0;    // slope of log d² against log τ
  double prefactor = 0;   // d² ≈ prefactor τ^exponent [m²]
  double fit_rms = 0;     // rms residual of the fit in ln d²
  std::vector<std::array<double, 2>> points;  // (τ, d²) on log-spaced lags
};

// d²(τ) = <|r(t+τ) - r(t)|²>_t on `lags` log-spaced lags in [tau_min, tau_max]
// of samples spaced `interval`. Throws InputError if the range does not fit.
MsdFit fit_msd(const std::vector<std::array<double, 2>>& xy, double interval, double tau_min,
               double tau_max, int lags = 16);

struct PeriodEstimate {
  double period = 0;  // mean time between upward crossings [s]; NaN if < 3 crossings
  double jitter = 0;  // standard deviation of those times / period
  int cycles = 0;
  double first_crossing = 0, last_crossing = 0;  // first and last counted upward crossing
};

// Upward crossings of the mid-range level, with a hysteresis of 10 % of the
// range so that noise does not count as a crossing.
PeriodEstimate crossing_period(const std::vector<double>& t, const std::vector<double>& v);

// Peak of the summed Hann-windowed periodograms of the series (uniformly
// spaced by `interval`), refined by a parabola through the log power, among
// periods in [min_period, max_period]. NaN when the series are constant.
double spectral_period(const std::vector<std::vector<double>>& series, double interval,
                       double min_period, double max_period);

// One period of a three-component waveform, from t0, resampled at `points`
// equally spaced phases by linear interpolation.
std::array<std::vector<double>, 3> cycle_waveform(const std::vector<double>& t,
                                                  const std::vector<std::array<double, 3>>& v,
                                                  double t0, double period, int points = 256);

struct WaveformMatch {
  double correlation = 0;  // Pearson correlation of all three components
  double shift = 0;        // best cyclic shift of b, as a fraction of its period
  double rms = 0;          // rms of a - shifted b
};
// The best cyclic shift of b onto a (same number of points). Both waveforms
// are normalised to their own period, so the periods are compared separately.
WaveformMatch match_waveforms(const std::array<std::vector<double>, 3>& a,
                              const std::array<std::vector<double>, 3>& b);

// The oscillation of the three targets x^t: its period from the upward
// crossings of x^t_1, and its last complete cycle (ending at the last
// crossing) resampled on 256 phases, for comparing waveforms.
struct Oscillation {
  PeriodEstimate period;
  double amplitude = 0;  // max - min of x^t_1 [m]
  std::array<std::vector<double>, 3> cycle;  // empty if there is no period
};
Oscillation oscillation(const std::vector<double>& t, const std::vector<std::array<double, 3>>& xt);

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
  MsdFit msd;
  double spectral_period = 0;  // dominant period of x^a [s]
  PeriodEstimate weight_period;  // crossings of x^a_1
};

// Statistics of the part of `track` after `transient`.
RunSummary summarise(const Track& track, double transient, double tau_min, double tau_max);

}  // namespace stsp::robot
