#pragma once
// The mean squared displacement d²(τ) of a planar track and its power law.
#include <array>
#include <vector>

namespace stsp::signal {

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

}  // namespace stsp::signal
