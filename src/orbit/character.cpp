// What a periodic orbit looks like: means, amplitudes, the order of the
// peaks, and which spatio-temporal permutation symmetries it keeps.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/orbit/character.hpp"
#include "internal.hpp"

namespace stsp {

namespace {

std::vector<std::vector<int>> cycles_of(const std::vector<int>& perm) {
  std::vector<std::vector<int>> cycles;
  std::vector<bool> seen(perm.size(), false);
  for (std::size_t i = 0; i < perm.size(); ++i) {
    if (seen[i]) continue;
    std::vector<int> c;
    for (int j = static_cast<int>(i); !seen[j]; j = perm[j]) {
      seen[j] = true;
      c.push_back(j);
    }
    cycles.push_back(c);
  }
  return cycles;
}

int permutation_order(const std::vector<int>& perm) {
  int order = 1;
  for (const auto& c : cycles_of(perm)) order = std::lcm(order, static_cast<int>(c.size()));
  return order;
}

}  // namespace

std::vector<std::vector<int>> detail::unit_permutations(const Model& m) {
  const int u = m.units();
  std::vector<std::vector<int>> perms;
  std::vector<int> p(std::max(u, 0));
  std::iota(p.begin(), p.end(), 0);
  if (u <= 0 || m.dim() % u != 0 || u > 6) return {p};
  do perms.push_back(p);
  while (std::next_permutation(p.begin(), p.end()));
  return perms;
}

Vec detail::permuted(const Model& m, const std::vector<int>& perm, const Vec& x) {
  const int u = static_cast<int>(perm.size());
  if (u == 0) return x;
  Vec y(x.size());
  for (int v = 0; v < m.dim() / u; ++v)
    for (int i = 0; i < u; ++i) y[v * u + i] = x[v * u + perm[i]];
  return y;
}

std::string detail::symmetry_summary(const std::vector<SymmetryElement>& elements, int units,
                                     int nonidentity, bool rotating_wave) {
  const bool synchronous =
      nonidentity > 0 && static_cast<int>(elements.size()) == nonidentity &&
      std::all_of(elements.begin(), elements.end(),
                  [](const SymmetryElement& e) { return e.shift == 0; });
  if (synchronous) return fmt::format("synchronous S{}", units);
  std::string s;
  if (rotating_wave) {
    s = fmt::format("rotating wave Z{}", units);
    // More than the cyclic group survives (e.g. also a reflection).
    if (elements.size() > static_cast<std::size_t>(units - 1))
      for (const auto& e : elements)
        if (cycles_of(e.permutation).size() != 1) {
          s += ' ';
          s += e.label();
        }
    return s;
  }
  if (elements.empty()) return "none";
  for (const auto& e : elements) {
    if (!s.empty()) s += ' ';
    s += e.label();
  }
  return s;
}

std::string peak_order_text(const std::vector<int>& order) {
  std::string s;
  for (int i : order) {
    if (!s.empty()) s += '-';
    s += std::to_string(i + 1);
  }
  return s;
}

std::string SymmetryElement::label() const {
  std::string s;
  for (const auto& c : cycles_of(permutation)) {
    if (c.size() < 2) continue;
    s += "(";
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (k) s += ' ';
      s += std::to_string(c[k] + 1);
    }
    s += ")";
  }
  if (s.empty()) s = "id";
  if (shift != 0) {
    const int g = std::gcd(shift, order);
    const int a = shift / g, b = order / g;
    s += a == 1 ? fmt::format("+T/{}", b) : fmt::format("+{}T/{}", a, b);
  }
  return s;
}

IntegratorOptions sampling_integrator(IntegratorOptions shooting) {
  shooting.method = Method::Dopri5;
  return shooting;
}

OrbitCharacter characterise_orbit(const Model& m, ConstVecRef x0, double period,
                                  const IntegratorOptions& opts, int samples,
                                  double symmetry_tolerance) {
  if (samples < 12 || samples % 12 != 0)
    throw InputError(fmt::format("orbit samples = {} must be a positive multiple of 12", samples));
  if (!(std::isfinite(period) && period > 0))
    throw InputError(fmt::format("orbit period {} must be > 0", period));
  const int n = m.dim(), units = m.units();
  OrbitCharacter c;
  c.period = period;
  c.samples = integrate_grid(m, x0, 0.0, period, period / samples, opts);
  if (static_cast<int>(c.samples.t.size()) != samples + 1)
    throw NumericalError("orbit sampling produced an unexpected grid");
  const Mat& X = c.samples.x;
  const auto one_period = X.leftCols(samples);  // the last column repeats the first

  // A shooting guess near k T converges to k traversals of the cycle: then
  // x(T / k) = x(0) already. Largest such k on the grid, deviations scaled by
  // each variable's range over the period.
  {
    const Vec range = (one_period.rowwise().maxCoeff() - one_period.rowwise().minCoeff());
    const Vec sc = range.cwiseMax(1e-3 * range.maxCoeff()).cwiseMax(1e-12);
    for (int k = 2; k <= 12; ++k) {
      if (samples % k != 0) continue;
      const double dev = ((X.col(samples / k) - X.col(0)).cwiseAbs().cwiseQuotient(sc)).maxCoeff();
      if (dev <= symmetry_tolerance) c.traversals = k;
    }
  }

  const int described = units > 0 ? units : n;
  const auto names = m.state_names();
  c.names.assign(names.begin(), names.begin() + described);
  c.mean.resize(described);
  c.amplitude.resize(described);
  c.peak_phase.resize(described);
  for (int i = 0; i < described; ++i) {
    const auto row = one_period.row(i);
    c.mean[i] = row.mean();
    c.amplitude[i] = 0.5 * (row.maxCoeff() - row.minCoeff());
    Eigen::Index j = 0;
    row.maxCoeff(&j);
    // A parabola through the largest sample and its neighbours places the
    // peak between grid points.
    const double a = row[(j + samples - 1) % samples], b = row[j], d = row[(j + 1) % samples];
    const double den = a - 2 * b + d;
    const double off = den < 0 ? 0.5 * (a - d) / den : 0.0;
    double ph = (static_cast<double>(j) + off) / samples;
    c.peak_phase[i] = ph - std::floor(ph);
  }
  if (units <= 0) {
    c.symmetry = "n/a";
    c.peak_order.resize(described);
    std::iota(c.peak_order.begin(), c.peak_order.end(), 0);
    std::sort(c.peak_order.begin(), c.peak_order.end(),
              [&](int a, int b) { return c.peak_phase[a] < c.peak_phase[b]; });
    return c;
  }
  c.peak_order.resize(units);
  std::iota(c.peak_order.begin(), c.peak_order.end(), 0);
  auto rel = [&](int i) {
    const double d = c.peak_phase[i] - c.peak_phase[0];
    return d - std::floor(d);
  };
  std::stable_sort(c.peak_order.begin(), c.peak_order.end(),
                   [&](int a, int b) { return rel(a) < rel(b); });

  if (n % units != 0 || units > 6) {
    c.symmetry = "n/a";
    return c;
  }
  const int blocks = n / units;
  // Deviations are measured per variable block (all x, all u, ...) relative
  // to that block's range, so a block that barely moves cannot hide one that does.
  // A block that stays (nearly) constant is measured on the scale of the
  // largest block range instead, so its numerical drift does not count.
  Vec scale(blocks);
  for (int v = 0; v < blocks; ++v) {
    const auto blk = one_period.middleRows(v * units, units);
    scale[v] = blk.maxCoeff() - blk.minCoeff();
  }
  scale = scale.cwiseMax(1e-3 * scale.maxCoeff()).cwiseMax(1e-12);
  std::vector<int> perm(units);
  std::iota(perm.begin(), perm.end(), 0);
  c.rotating_wave_deviation = INFINITY;
  int nonidentity = 0;
  while (std::next_permutation(perm.begin(), perm.end())) {
    ++nonidentity;
    const int order = permutation_order(perm);
    if (samples % order != 0) continue;
    const bool full_cycle = cycles_of(perm).size() == 1;
    for (int j = 0; j < order; ++j) {
      const int s = j * samples / order;
      double dev = 0;
      for (int t = 0; t < samples && dev <= 1e3; ++t)
        for (int v = 0; v < blocks; ++v)
          for (int i = 0; i < units; ++i)
            dev = std::max(dev, std::abs(one_period(v * units + perm[i], t) -
                                         one_period(v * units + i, (t + s) % samples)) /
                                    scale[v]);
      if (full_cycle && units > 1 && std::gcd(j, units) == 1)
        c.rotating_wave_deviation = std::min(c.rotating_wave_deviation, dev);
      if (dev <= symmetry_tolerance) c.symmetries.push_back({perm, j, order, dev});
    }
  }
  c.rotating_wave = c.rotating_wave_deviation <= symmetry_tolerance;
  c.symmetry = detail::symmetry_summary(c.symmetries, units, nonidentity, c.rotating_wave);
  return c;
}

}  // namespace stsp
