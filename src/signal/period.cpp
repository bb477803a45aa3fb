#include "stsp/signal/period.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <unsupported/Eigen/FFT>

namespace stsp::signal {

namespace {
// Signals that move less than this (a nanometre for positions) are at rest:
// what is left is round-off, and its "period" would be noise.
constexpr double still_range = 1e-9;
}  // namespace

PeriodEstimate crossing_period(const std::vector<double>& t, const std::vector<double>& v) {
  PeriodEstimate p;
  p.period = p.jitter = p.first_crossing = p.last_crossing = NAN;
  if (v.size() < 3) return p;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double range = *hi - *lo;
  if (!(range > still_range)) return p;
  const double mid = 0.5 * (*lo + *hi), low = mid - 0.1 * range;
  std::vector<double> up;
  bool armed = false;
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (v[k - 1] < low) armed = true;
    if (armed && v[k - 1] < mid && v[k] >= mid) {
      up.push_back(t[k - 1] + (mid - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]));
      armed = false;
    }
  }
  if (up.size() < 3) return p;
  std::vector<double> d;
  for (std::size_t i = 1; i < up.size(); ++i) d.push_back(up[i] - up[i - 1]);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  double var = 0;
  for (double x : d) var += (x - mean) * (x - mean);
  p.period = mean;
  p.jitter = std::sqrt(var / static_cast<double>(d.size())) / mean;
  p.cycles = static_cast<int>(d.size());
  p.first_crossing = up.front();
  p.last_crossing = up.back();
  return p;
}

double spectral_period(const std::vector<std::vector<double>>& series, double interval,
                       double min_period, double max_period) {
  if (series.empty() || series.front().size() < 16) return NAN;
  const std::size_t n = series.front().size();
  double range = 0;
  for (const auto& s : series) {
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    range = std::max(range, *hi - *lo);
  }
  if (!(range > still_range)) return NAN;
  // Zero padding to a power of two keeps kissfft fast for any length (a
  // length with a large prime factor is quadratic) and only refines the bins.
  std::size_t nfft = 1;
  while (nfft < n) nfft *= 2;
  std::vector<double> power(nfft / 2 + 1, 0.0), w(nfft, 0.0);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  for (const auto& s : series) {
    const double mean = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double hann = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k) /
                                               static_cast<double>(n - 1));
      w[k] = hann * (s[k] - mean);
    }
    fft.fwd(spec, w);
    for (std::size_t k = 0; k < power.size(); ++k) power[k] += std::norm(spec[k]);
  }
  const double df = 1.0 / (interval * static_cast<double>(nfft));
  std::size_t best = 0;
  for (std::size_t k = 1; k + 1 < power.size(); ++k) {
    const double f = df * static_cast<double>(k);
    if (f < 1.0 / max_period || f > 1.0 / min_period) continue;
    if (best == 0 || power[k] > power[best]) best = k;
  }
  if (best == 0 || !(power[best] > 0)) return NAN;
  double shift = 0.0;
  const double a = std::log(power[best - 1]), b = std::log(power[best]),
               c = std::log(power[best + 1]);
  if (std::isfinite(a) && std::isfinite(c) && a - 2 * b + c < 0)
    shift = 0.5 * (a - c) / (a - 2 * b + c);
  return 1.0 / (df * (static_cast<double>(best) + shift));
}

}  // namespace stsp::signal
