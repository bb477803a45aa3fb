#include "stsp/signal/returns.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numeric>

#include "stsp/core/error.hpp"

namespace stsp::signal {

namespace {

// Lagrange weights of the nodes x[0..3] at x, and their derivatives.
void lagrange(const std::array<double, 4>& x, double at, std::array<double, 4>& w,
              std::array<double, 4>& dw) {
  for (int j = 0; j < 4; ++j) {
    double p = 1.0, dp = 0.0;
    for (int m = 0; m < 4; ++m) {
      if (m == j) continue;
      const double f = (at - x[m]) / (x[j] - x[m]);
      dp = dp * f + p / (x[j] - x[m]);
      p *= f;
    }
    w[j] = p;
    dw[j] = dp;
  }
}

double norm_distance(const std::vector<double>& a, const std::vector<double>& b,
                     const std::vector<double>& scale) {
  double s = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    const double d = (a[c] - b[c]) / scale[c];
    s += d * d;
  }
  return std::sqrt(s);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

SectionReturns section_returns(const std::vector<double>& t,
                               const std::vector<std::vector<double>>& states, int coordinate) {
  SectionReturns r;
  r.coordinate = coordinate;
  const std::size_t n = t.size();
  if (states.size() != n)
    throw NumericalError(fmt::format("{} states for {} times", states.size(), n));
  if (n < 4) return r;
  const std::size_t dim = states.front().size();
  if (coordinate < 0 || static_cast<std::size_t>(coordinate) >= dim)
    throw NumericalError(fmt::format("section coordinate {} outside a state of {}", coordinate,
                                     dim));
  std::vector<double> lo(states.front()), hi(states.front());
  for (const auto& s : states)
    for (std::size_t c = 0; c < dim; ++c) {
      lo[c] = std::min(lo[c], s[c]);
      hi[c] = std::max(hi[c], s[c]);
    }
  r.scale.resize(dim);
  for (std::size_t c = 0; c < dim; ++c) r.scale[c] = hi[c] > lo[c] ? hi[c] - lo[c] : 1.0;
  const auto cc = static_cast<std::size_t>(coordinate);
  const double range = hi[cc] - lo[cc];
  if (!(range > 0)) return r;
  r.level = 0.5 * (lo[cc] + hi[cc]);
  const double rearm = r.level - 0.1 * range;
  bool armed = false;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = states[k][cc], b = states[k + 1][cc];
    if (a < rearm) armed = true;
    if (!(armed && a < r.level && b >= r.level)) continue;
    armed = false;
    // Linear first; the cubic through k-1..k+2 where those samples exist.
    double tc = t[k] + (r.level - a) / (b - a) * (t[k + 1] - t[k]);
    std::vector<double> x(dim);
    if (k >= 1 && k + 2 < n) {
      const std::array<double, 4> nodes{t[k - 1], t[k], t[k + 1], t[k + 2]};
      std::array<double, 4> w{}, dw{};
      for (int it = 0; it < 8; ++it) {
        lagrange(nodes, tc, w, dw);
        double v = 0, dv = 0;
        for (int j = 0; j < 4; ++j) {
          v += w[j] * states[k - 1 + static_cast<std::size_t>(j)][cc];
          dv += dw[j] * states[k - 1 + static_cast<std::size_t>(j)][cc];
        }
        if (!(dv > 0)) break;
        const double next = std::clamp(tc - (v - r.level) / dv, t[k], t[k + 1]);
        const bool done = std::abs(next - tc) <= 1e-15 * std::max(1.0, std::abs(tc));
        tc = next;
        if (done) break;
      }
      lagrange(nodes, tc, w, dw);
      for (std::size_t c = 0; c < dim; ++c) {
        double v = 0;
        for (int j = 0; j < 4; ++j) v += w[j] * states[k - 1 + static_cast<std::size_t>(j)][c];
        x[c] = v;
      }
    } else {
      const double f = (tc - t[k]) / (t[k + 1] - t[k]);
      for (std::size_t c = 0; c < dim; ++c)
        x[c] = states[k][c] + f * (states[k + 1][c] - states[k][c]);
    }
    r.t.push_back(tc);
    r.state.push_back(std::move(x));
  }
  return r;
}

ReturnStatistics return_statistics(const SectionReturns& r, double tolerance, int max_k) {
  ReturnStatistics s;
  const int n = static_cast<int>(r.state.size());
  s.returns = n;
  s.spread = s.stretch = NAN;
  if (n < max_k + 8) return s;
  double best = INFINITY;
  for (int k = 1; k <= max_k; ++k) {
    std::vector<double> d;
    for (int i = 0; i + k < n; ++i)
      d.push_back(norm_distance(r.state[static_cast<std::size_t>(i + k)],
                                r.state[static_cast<std::size_t>(i)], r.scale));
    const double m = median(d);
    s.spread_k.push_back(m);
    if (m < best) {
      best = m;
      s.best_k = k;
    }
    if (s.period_returns == 0 && m < tolerance) s.period_returns = k;
  }
  s.spread = best;
  if (s.period_returns > 0) {
    const int k = s.period_returns;
    const int periods = (n - 1) / k;
    s.period = (r.t[static_cast<std::size_t>(periods * k)] - r.t.front()) / periods;
  }
  double sum = 0;
  int count = 0;
  for (int i = 0; i + 1 < n; ++i) {
    double nearest = INFINITY;
    int m = -1;
    for (int j = 0; j + 1 < n; ++j) {
      if (std::abs(j - i) <= 1) continue;
      const double d = norm_distance(r.state[static_cast<std::size_t>(i)],
                                     r.state[static_cast<std::size_t>(j)], r.scale);
      if (d > 0 && d < nearest) {
        nearest = d;
        m = j;
      }
    }
    if (m < 0) continue;
    const double image = norm_distance(r.state[static_cast<std::size_t>(i + 1)],
                                       r.state[static_cast<std::size_t>(m + 1)], r.scale);
    if (!(image > 0)) continue;
    sum += std::log(image / nearest);
    ++count;
  }
  if (count > 0) s.stretch = sum / count;
  return s;
}

}  // namespace stsp::signal
