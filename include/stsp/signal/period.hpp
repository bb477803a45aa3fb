#pragma once
// The period of a sampled oscillation: from crossings of its mid-range level,
// and from the peak of its periodogram.
#include <vector>

namespace stsp::signal {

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

}  // namespace stsp::signal
