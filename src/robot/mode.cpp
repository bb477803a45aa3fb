#include "stsp/robot/mode.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/signal/period.hpp"
#include "stsp/signal/waveform.hpp"

namespace stsp::robot {

std::string mode_name(Mode m) {
  switch (m) {
    case Mode::Rest: return "rest";
    case Mode::Circle: return "circle";
    case Mode::Torus: return "torus";
    case Mode::Snake: return "snake";
    case Mode::Chaos: return "chaos";
    case Mode::Other: return "other";
  }
  return "other";
}

std::string symmetry_name(WeightSymmetry s) {
  switch (s) {
    case WeightSymmetry::Z3: return "Z3";
    case WeightSymmetry::TwoPlusOne: return "2+1";
    case WeightSymmetry::None: return "none";
  }
  return "none";
}

ModeContext mode_context(const WorldConfig& c, int robot) {
  const auto& r = c.robots.at(static_cast<std::size_t>(robot));
  ModeContext ctx;
  ctx.radius = c.body.radius;
  ctx.target_range = 2.0 * r.network.p * r.network.r;
  ctx.noise_sigma = r.noise_sigma;
  ctx.ground = c.layout.ground;
  return ctx;
}

namespace {

using C = std::complex<double>;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// Distance of a fraction of a period from the nearest multiple of `target`.
double cyclic_distance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

std::array<WeightStats, 3> weight_stats(const Track& tr, std::size_t a, std::size_t b) {
  std::array<WeightStats, 3> out;
  std::vector<double> t(tr.t.begin() + static_cast<long>(a), tr.t.begin() + static_cast<long>(b));
  for (std::size_t c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (std::size_t k = a; k < b; ++k) v.push_back(tr.xa[k][c]);
    auto& s = out[c];
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    s.amplitude = *hi - *lo;
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    s.uptime = static_cast<double>(std::count_if(v.begin(), v.end(),
                                                 [&](double x) { return x > s.mean; })) /
               static_cast<double>(v.size());
    s.period = signal::crossing_period(t, v).period;
  }
  return out;
}

bool alike(const WeightStats& a, const WeightStats& b, double tol, double range) {
  return std::abs(a.mean - b.mean) <= tol * range &&
         std::abs(a.amplitude - b.amplitude) <= tol * range &&
         std::abs(a.uptime - b.uptime) <= tol;
}

// Best cyclic shift s (fraction of the period) with a[p] ≈ b[p + s].
double best_shift(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  double best = -INFINITY;
  std::size_t arg = 0;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / static_cast<double>(n);
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / static_cast<double>(n);
  for (std::size_t s = 0; s < n; ++s) {
    double c = 0;
    for (std::size_t p = 0; p < n; ++p) c += (a[p] - ma) * (b[(p + s) % n] - mb);
    if (c > best) {
      best = c;
      arg = s;
    }
  }
  return static_cast<double>(arg) / static_cast<double>(n);
}

C position_at(const Track& tr, double t, std::size_t& k) {
  while (k + 2 < tr.t.size() && tr.t[k + 1] < t) ++k;
  const double f = (t - tr.t[k]) / (tr.t[k + 1] - tr.t[k]);
  return {tr.xy[k][0] + f * (tr.xy[k + 1][0] - tr.xy[k][0]),
          tr.xy[k][1] + f * (tr.xy[k + 1][1] - tr.xy[k][1])};
}

}  // namespace

ModeResult classify_mode(const Track& tr, double transient, const ModeContext& ctx,
                         const ModeThresholds& th) {
  std::size_t k0 = 0;
  while (k0 < tr.t.size() && tr.t[k0] < transient - 1e-12) ++k0;
  const std::size_t n = tr.t.size();
  if (tr.network.size() != n || tr.xa.size() != n || tr.xy.size() != n || tr.path.size() != n)
    throw InputError("a track's series must have one sample per time");
  ModeResult m;
  if (n < k0 + 16) {
    m.reason = fmt::format("the window after {} s holds {} samples: too few to name a mode",
                           transient, n - std::min(n, k0));
    return m;
  }
  const double window = tr.t[n - 1] - tr.t[k0];

  // At rest?
  m.weights = weight_stats(tr, k0, n);
  double weight_range = 0;
  for (const auto& w : m.weights) weight_range = std::max(weight_range, w.amplitude);
  const double path = tr.path[n - 1] - tr.path[k0];
  if (weight_range <= th.rest * ctx.target_range && path <= th.rest * ctx.radius) {
    m.mode = Mode::Rest;
    m.reason = fmt::format("at rest: weights move {:.2g} m, the robot {:.2g} m", weight_range,
                           path);
    // Symmetry of where the weights rest.
    int pairs = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        pairs += std::abs(m.weights[static_cast<std::size_t>(i)].mean -
                          m.weights[static_cast<std::size_t>(j)].mean) <=
                 th.alike_periodic * ctx.target_range;
    m.symmetry = pairs == 3 ? WeightSymmetry::Z3
                 : pairs == 1 ? WeightSymmetry::TwoPlusOne
                              : WeightSymmetry::None;
    return m;
  }

  // Returns of the network state to the section of its most active neuron.
  std::vector<double> t(tr.t.begin() + static_cast<long>(k0), tr.t.end());
  std::vector<std::vector<double>> net;
  for (std::size_t k = k0; k < n; ++k) net.emplace_back(tr.network[k].begin(), tr.network[k].end());
  int neuron = 0;
  double widest = -1;
  for (int i = 0; i < 3; ++i) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : net) {
      lo = std::min(lo, s[static_cast<std::size_t>(i)]);
      hi = std::max(hi, s[static_cast<std::size_t>(i)]);
    }
    if (hi - lo > widest) {
      widest = hi - lo;
      neuron = i;
    }
  }
  m.section_neuron = neuron + 1;
  const auto sec = signal::section_returns(t, net, neuron);
  const double tolerance = th.periodic + th.noise_gain * ctx.noise_sigma;
  m.returns = signal::return_statistics(sec, tolerance, th.max_k);
  const auto& rs = m.returns;
  if (rs.returns < th.max_k + 8) {
    m.mode = Mode::Other;
    m.reason = fmt::format("only {} returns to the section in {:.4g} s: too few to tell",
                           rs.returns, window);
    return m;
  }

  if (rs.period_returns == 0) {
    // A curve or a cloud.
    m.weights = weight_stats(tr, k0, n);
    const double tol = th.alike;
    const bool a01 = alike(m.weights[0], m.weights[1], tol, ctx.target_range);
    const bool a12 = alike(m.weights[1], m.weights[2], tol, ctx.target_range);
    const bool a02 = alike(m.weights[0], m.weights[2], tol, ctx.target_range);
    const int pairs = a01 + a12 + a02;
    m.symmetry = pairs == 3 ? WeightSymmetry::Z3
                 : pairs == 1 ? WeightSymmetry::TwoPlusOne
                              : WeightSymmetry::None;
    const std::string base =
        fmt::format("not periodic: returns spread {:.2g} (> {:.2g}) for every k <= {}, stretch "
                    "{:.3g} per return",
                    rs.spread, tolerance, th.max_k, rs.stretch);
    const bool stretched = rs.stretch > th.stretch;
    if (ctx.lyapunov && ctx.lyapunov_se) {
      const double l = *ctx.lyapunov, se = *ctx.lyapunov_se;
      m.mode = l > 3 * se || (stretched && l > 0) ? Mode::Chaos
               : l >= -3 * se                     ? Mode::Torus
                                                  : Mode::Other;
      m.reason = fmt::format("{}; Lyapunov {:.3g} ± {:.2g} /s", base, l, se);
    } else {
      m.mode = stretched ? Mode::Chaos : Mode::Torus;
      m.reason = fmt::format("{} ({} {:.3g})", base, stretched ? ">" : "<=", th.stretch);
    }
    return m;
  }

  // Periodic: statistics over whole periods.
  const int kr = rs.period_returns;
  const int periods = (rs.returns - 1) / kr;
  m.period = rs.period;
  const double ta = sec.t.front(), tb = sec.t[static_cast<std::size_t>(periods * kr)];
  std::size_t a = k0, b = k0;
  while (a < n && tr.t[a] < ta) ++a;
  b = a;
  while (b < n && tr.t[b] <= tb) ++b;
  m.weights = weight_stats(tr, a, b);
  const double tol = th.alike_periodic;
  const bool a01 = alike(m.weights[0], m.weights[1], tol, ctx.target_range);
  const bool a12 = alike(m.weights[1], m.weights[2], tol, ctx.target_range);
  const bool a02 = alike(m.weights[0], m.weights[2], tol, ctx.target_range);
  const auto wave = signal::cycle_waveform(t, std::vector<std::array<double, 3>>(
                                                  tr.xa.begin() + static_cast<long>(k0), tr.xa.end()),
                                           ta, m.period);
  m.shift = {best_shift(wave[0], wave[1]), best_shift(wave[1], wave[2]),
             best_shift(wave[0], wave[2])};
  const bool thirds =
      cyclic_distance(m.shift[0], m.shift[1]) <= th.third &&
      std::min(std::abs(m.shift[0] - 1.0 / 3), std::abs(m.shift[0] - 2.0 / 3)) <= th.third;
  const int pairs = a01 + a12 + a02;
  m.symmetry = pairs == 3 && thirds ? WeightSymmetry::Z3
               : pairs == 1         ? WeightSymmetry::TwoPlusOne
                                    : WeightSymmetry::None;

  // The rigid motion per period, from the positions at the returns.
  std::vector<C> z;
  std::size_t cursor = k0;
  for (double tc : sec.t) z.push_back(position_at(tr, tc, cursor));
  std::vector<C> d;
  for (std::size_t i = 0; i + static_cast<std::size_t>(kr) < z.size(); ++i)
    d.push_back(z[i + static_cast<std::size_t>(kr)] - z[i]);
  double turn = 0, disp = 0;
  int turns = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    disp += std::abs(d[i]);
    if (i + static_cast<std::size_t>(kr) < d.size() && std::abs(d[i]) > 0) {
      turn += wrap(std::arg(d[i + static_cast<std::size_t>(kr)] / d[i]));
      ++turns;
    }
  }
  m.displacement_per_period = disp / static_cast<double>(d.size());
  m.turn_per_period = turns > 0 ? turn / turns : 0.0;
  m.total_turn = std::abs(m.turn_per_period) * window / m.period;
  if (!ctx.ground) {
    m.mode = Mode::Other;
    m.reason = fmt::format("periodic: {} return{} per period of {:.6g} s; no ground to move on",
                           kr, kr == 1 ? "" : "s", m.period);
    return m;
  }
  const std::string periodic =
      fmt::format("periodic: {} return{} per period of {:.6g} s, spread {:.2g} (< {:.2g})", kr,
                  kr == 1 ? "" : "s", m.period, rs.spread_k[static_cast<std::size_t>(kr - 1)],
                  tolerance);
  if (m.displacement_per_period <= th.rest * ctx.radius) {
    m.mode = Mode::Other;
    m.reason = fmt::format("{}; the robot moves {:.2g} m per period: it oscillates in place",
                           periodic, m.displacement_per_period);
    return m;
  }
  if (m.total_turn < th.straight_turn) {
    m.mode = Mode::Snake;
    m.reason = fmt::format("{}; {:.4g} m and a turn of {:.2g} rad per period, {:.2g} rad over "
                           "the window (< {:.3g}): straight",
                           periodic, m.displacement_per_period, m.turn_per_period, m.total_turn,
                           th.straight_turn);
    return m;
  }
  // Centre of the rigid motion: z_{n+k} = c + e^{iΔθ} (z_n - c).
  const C rot = std::polar(1.0, m.turn_per_period);
  C centre = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    centre += (z[i + static_cast<std::size_t>(kr)] - rot * z[i]) / (1.0 - rot);
  centre /= static_cast<double>(d.size());
  m.centre = {centre.real(), centre.imag()};
  double sum = 0, lo = INFINITY, hi = 0;
  for (std::size_t k = k0; k < n; ++k) {
    const double r = std::abs(C(tr.xy[k][0], tr.xy[k][1]) - centre);
    sum += r;
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  m.radius = sum / static_cast<double>(n - k0);
  m.inner = lo / m.radius;
  m.outer = hi / m.radius;
  const bool ring = m.inner >= 1 - th.annulus && m.outer <= 1 + th.annulus;
  m.mode = ring ? Mode::Circle : Mode::Torus;
  m.reason = fmt::format("{}; a turn of {:.4g} rad per period ({:.3g} rad over the window); the "
                         "path keeps {:.3g}-{:.3g} of its mean distance {:.4g} m from the centre "
                         "({})",
                         periodic, m.turn_per_period, m.total_turn, m.inner, m.outer, m.radius,
                         ring ? "a ring" : "loops in and out");
  return m;
}

std::string mode_rule(const ModeThresholds& th) {
  return fmt::format(
      "mode rule (docs/robot-modes.md):\n"
      "  rest:   weights move < {rest:g} of 2pR and the robot < {rest:g} R (a resting robot's "
      "transients decay at >= 1/s);\n"
      "  periodic when the network's returns to the section x_i = mid-range (most active "
      "neuron) repeat after k <= {k} returns within {per:g} + {ng:g} sigma of the orbit's size "
      "(the section's interpolation error is ~1e-7, sensor noise sigma adds ~0.1 sigma):\n"
      "    snake  if the heading turns < {st:.3g} rad over the whole window,\n"
      "    circle if the path keeps within 1 +- {an:g} of its mean distance from the centre of "
      "the rigid motion per period,\n"
      "    torus  otherwise (loops that precess about that centre);\n"
      "  not periodic: chaos if the return map stretches nearest returns by more than e^{sr:.3g} "
      "(with --lyapunov: and lambda > 0, or lambda > 3 SE alone), torus if it only rotates them "
      "(and lambda >= -3 SE);\n"
      "  other: too few returns, oscillation in place or without ground, or lambda < -3 SE "
      "without a period.\n"
      "  symmetry: Z3 = three weights alike (mean, amplitude within {ap:g} x 2pR, up-time "
      "within {ap:g}; {al:g} when not periodic) and shifted by thirds (+-{th:g}); 2+1 = exactly "
      "two alike; none otherwise.",
      fmt::arg("rest", th.rest), fmt::arg("k", th.max_k), fmt::arg("per", th.periodic),
      fmt::arg("ng", th.noise_gain), fmt::arg("st", th.straight_turn),
      fmt::arg("an", th.annulus), fmt::arg("sr", th.stretch), fmt::arg("ap", th.alike_periodic),
      fmt::arg("al", th.alike), fmt::arg("th", th.third));
}

}  // namespace stsp::robot
