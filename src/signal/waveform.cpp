#include "stsp/signal/waveform.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"

namespace stsp::signal {

std::array<std::vector<double>, 3> cycle_waveform(const std::vector<double>& t,
                                                  const std::vector<std::array<double, 3>>& v,
                                                  double t0, double period, int points) {
  if (t.size() < 2 || !(t0 >= t.front()) || !(t0 + period <= t.back()))
    throw NumericalError(fmt::format("cycle [{}, {}] s is not inside the sampled run", t0,
                                     t0 + period));
  std::array<std::vector<double>, 3> out;
  std::size_t k = 0;
  for (int j = 0; j < points; ++j) {
    const double tj = t0 + period * j / points;
    while (k + 2 < t.size() && t[k + 1] < tj) ++k;
    const double a = (tj - t[k]) / (t[k + 1] - t[k]);
    for (std::size_t c = 0; c < 3; ++c) out[c].push_back((1 - a) * v[k][c] + a * v[k + 1][c]);
  }
  return out;
}

WaveformMatch match_waveforms(const std::array<std::vector<double>, 3>& a,
                              const std::array<std::vector<double>, 3>& b) {
  const std::size_t n = a[0].size();
  if (n == 0 || b[0].size() != n)
    throw NumericalError("waveforms to compare must have the same, non-zero length");
  auto stats = [n](const std::array<std::vector<double>, 3>& w, double& mean, double& sd) {
    double s = 0, ss = 0;
    for (const auto& c : w)
      for (double x : c) s += x;
    mean = s / (3.0 * static_cast<double>(n));
    for (const auto& c : w)
      for (double x : c) ss += (x - mean) * (x - mean);
    sd = std::sqrt(ss / (3.0 * static_cast<double>(n)));
  };
  double ma, sa, mb, sb;
  stats(a, ma, sa);
  stats(b, mb, sb);
  WaveformMatch best;
  best.correlation = -INFINITY;
  for (std::size_t s = 0; s < n; ++s) {
    double cov = 0, sq = 0;
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t k = 0; k < n; ++k) {
        const double bb = b[c][(k + s) % n];
        cov += (a[c][k] - ma) * (bb - mb);
        sq += (a[c][k] - bb) * (a[c][k] - bb);
      }
    const double r = cov / (3.0 * static_cast<double>(n) * sa * sb);
    if (r > best.correlation) {
      best.correlation = r;
      best.shift = static_cast<double>(s) / static_cast<double>(n);
      best.rms = std::sqrt(sq / (3.0 * static_cast<double>(n)));
    }
  }
  return best;
}

Oscillation oscillation(const std::vector<double>& t,
                        const std::vector<std::array<double, 3>>& xt) {
  Oscillation o;
  std::vector<double> x1(xt.size());
  for (std::size_t k = 0; k < xt.size(); ++k) x1[k] = xt[k][0];
  o.period = crossing_period(t, x1);
  if (!x1.empty()) {
    const auto [lo, hi] = std::minmax_element(x1.begin(), x1.end());
    o.amplitude = *hi - *lo;
  }
  if (std::isfinite(o.period.period))
    o.cycle = cycle_waveform(t, xt, o.period.last_crossing - o.period.period, o.period.period);
  return o;
}

}  // namespace stsp::signal
