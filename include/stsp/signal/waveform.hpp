#pragma once
// One cycle of a three-component oscillation and the comparison of two such
// waveforms up to a cyclic shift.
#include <array>
#include <vector>

#include "stsp/signal/period.hpp"

namespace stsp::signal {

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

}  // namespace stsp::signal
