#include "stsp/signal/msd.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"

namespace stsp::signal {

MsdFit fit_msd(const std::vector<std::array<double, 2>>& xy, double interval, double tau_min,
               double tau_max, int lags) {
  const double span = interval * static_cast<double>(xy.size() > 0 ? xy.size() - 1 : 0);
  if (!(tau_min > 0 && tau_max > tau_min && tau_max <= 0.5 * span))
    throw InputError(fmt::format(
        "MSD lag range [{}, {}] s must satisfy 0 < min < max <= half the analysed window ({} s)",
        tau_min, tau_max, 0.5 * span));
  if (lags < 2) throw InputError(fmt::format("MSD needs at least 2 lags, not {}", lags));
  MsdFit f;
  f.tau_min = tau_min;
  f.tau_max = tau_max;
  std::vector<long> steps;
  for (int j = 0; j < lags; ++j) {
    const double tau = tau_min * std::pow(tau_max / tau_min, j / (lags - 1.0));
    const long s = std::max(1L, std::lround(tau / interval));
    if (steps.empty() || s != steps.back()) steps.push_back(s);
  }
  const long n = static_cast<long>(xy.size());
  for (long s : steps) {
    double sum = 0.0;
    for (long k = 0; k + s < n; ++k) {
      const double dx = xy[static_cast<std::size_t>(k + s)][0] - xy[static_cast<std::size_t>(k)][0];
      const double dy = xy[static_cast<std::size_t>(k + s)][1] - xy[static_cast<std::size_t>(k)][1];
      sum += dx * dx + dy * dy;
    }
    f.points.push_back({static_cast<double>(s) * interval, sum / static_cast<double>(n - s)});
  }
  // Least squares in log-log; a robot at rest gives d² = 0 and no exponent.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(f.points.size());
  for (const auto& [tau, d2] : f.points) {
    if (!(d2 > 0)) {
      f.exponent = f.prefactor = f.fit_rms = NAN;
      return f;
    }
    const double lx = std::log(tau), ly = std::log(d2);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
  }
  f.exponent = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  const double b = (sy - f.exponent * sx) / m;
  f.prefactor = std::exp(b);
  double rss = 0;
  for (const auto& [tau, d2] : f.points) {
    const double r = std::log(d2) - (b + f.exponent * std::log(tau));
    rss += r * r;
  }
  f.fit_rms = std::sqrt(rss / m);
  return f;
}

}  // namespace stsp::signal
