#include "stsp/robot/summary.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <numeric>
#include <unsupported/Eigen/FFT>

#include "stsp/core/error.hpp"
#include "stsp/integrate/integrator.hpp"

namespace stsp::robot {

namespace {
// Weights that move less than this (a nanometre) are at rest: what is left
// is round-off of the physics, and its "period" would be noise.
constexpr double still_range = 1e-9;
}  // namespace

long steps_in(double interval, double dt, const std::string& what) {
  if (!(std::isfinite(interval) && interval > 0))
    throw InputError(fmt::format("{} = {} must be > 0 s", what, interval));
  const double ratio = interval / dt;
  const long n = std::lround(ratio);
  if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-9 * ratio)
    throw InputError(
        fmt::format("{} = {} s is not a whole multiple of the step {} s", what, interval, dt));
  return n;
}

RunRecord run(World& world, double t_end, double track_interval, double sample_interval,
              const std::function<void(const World&)>& on_sample) {
  const double dt = world.config().dt;
  const long track_every = steps_in(track_interval, dt, "track interval");
  const long sample_every = sample_interval > 0 ? steps_in(sample_interval, dt, "--sample") : 0;
  const long end = std::lround(t_end / dt);
  if (!(std::isfinite(t_end) && static_cast<double>(end) * dt >= world.time()))
    throw InputError(fmt::format("end time {} s lies before the world's time {} s", t_end,
                                 world.time()));
  RunRecord rec;
  rec.tracks.resize(static_cast<std::size_t>(world.robot_count()));
  for (auto& tr : rec.tracks) tr.interval = track_interval;
  for (long k = world.steps();; world.step(), ++k) {
    if (k % track_every == 0) {
      for (int i = 0; i < world.robot_count(); ++i) {
        const auto s = world.robot(i);
        auto& tr = rec.tracks[static_cast<std::size_t>(i)];
        tr.t.push_back(world.time());
        tr.path.push_back(world.path_length(i));
        tr.xy.push_back({s.position[0], s.position[1]});
        tr.xa.push_back(s.xa);
        tr.xt.push_back(s.xt);
      }
      const auto d = world.diagnostics();
      rec.max_slider_error = std::max(rec.max_slider_error, d.slider_error);
      rec.max_kinetic_energy = std::max(rec.max_kinetic_energy, d.kinetic_energy);
    }
    if (sample_every && k % sample_every == 0 && on_sample) on_sample(world);
    if (k >= end) break;
  }
  return rec;
}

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

RunSummary summarise(const Track& tr, double transient, double tau_min, double tau_max) {
  std::size_t k0 = 0;
  while (k0 < tr.t.size() && tr.t[k0] < transient - 1e-12) ++k0;
  if (tr.t.size() < k0 + 3)
    throw InputError(fmt::format("transient {} s leaves no samples to analyse (run ends at {} s)",
                                 transient, tr.t.empty() ? 0.0 : tr.t.back()));
  RunSummary s;
  const std::size_t k1 = tr.t.size() - 1;
  s.window = tr.t[k1] - tr.t[k0];
  s.distance = tr.path[k1] - tr.path[k0];
  s.mean_speed = s.distance / s.window;
  s.displacement = std::hypot(tr.xy[k1][0] - tr.xy[k0][0], tr.xy[k1][1] - tr.xy[k0][1]);
  s.xmin = s.xmax = tr.xy[k0][0];
  s.ymin = s.ymax = tr.xy[k0][1];
  for (std::size_t k = k0; k <= k1; ++k) {
    s.xmin = std::min(s.xmin, tr.xy[k][0]);
    s.xmax = std::max(s.xmax, tr.xy[k][0]);
    s.ymin = std::min(s.ymin, tr.xy[k][1]);
    s.ymax = std::max(s.ymax, tr.xy[k][1]);
  }
  const std::vector<std::array<double, 2>> xy(tr.xy.begin() + static_cast<long>(k0), tr.xy.end());
  s.msd = fit_msd(xy, tr.interval, tau_min, tau_max);
  std::vector<std::vector<double>> xa(3);
  std::vector<double> t(tr.t.begin() + static_cast<long>(k0), tr.t.end());
  for (std::size_t k = k0; k <= k1; ++k)
    for (std::size_t c = 0; c < 3; ++c) xa[c].push_back(tr.xa[k][c]);
  // Periods between 0.05 s and a quarter of the window: slower drifts are
  // not an oscillation of the weights.
  s.spectral_period = spectral_period(xa, tr.interval, 0.05, 0.25 * s.window);
  s.weight_period = crossing_period(t, xa[0]);
  return s;
}

}  // namespace stsp::robot

namespace stsp::robot {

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

TargetSeries isolated_targets(const StspParameters& p, double transient, double t_end,
                              double interval) {
  if (!(transient >= 0 && t_end > transient))
    throw InputError(fmt::format("isolated run [{}, {}] s is empty", transient, t_end));
  if (p.n != 3)
    throw InputError(fmt::format("the robot's network has 3 neurons, not {}", p.n));
  IsolatedNetwork net(p);
  IntegratorOptions io;
  io.rtol = 1e-10;
  io.atol = 1e-12;
  auto integ = make_integrator(net, io);
  integ->reset(0.0, net.default_initial_state());
  if (transient > 0) integ->advance(transient);
  const Trajectory tr = integrate_grid(net, integ->state(), transient, t_end, interval, io);
  TargetSeries out;
  out.t = tr.t;
  Vec xt(3);
  for (Eigen::Index k = 0; k < tr.x.cols(); ++k) {
    net.targets(tr.x.col(k), xt);
    out.xt.push_back({xt[0], xt[1], xt[2]});
  }
  return out;
}

}  // namespace stsp::robot
