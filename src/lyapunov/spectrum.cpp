#include "stsp/lyapunov/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/core/random.hpp"

namespace stsp {

void LyapunovOptions::validate() const {
  auto bad = [](const std::string& what) { throw InputError(what); };
  if (exponents < 0) bad(fmt::format("number of exponents {} must be >= 0 (0: all)", exponents));
  if (!(transient >= 0 && std::isfinite(transient)))
    bad(fmt::format("transient {} must be a finite time >= 0 s", transient));
  if (!(align >= 0 && std::isfinite(align)))
    bad(fmt::format("alignment time {} must be a finite time >= 0 s", align));
  if (!(duration > 0 && std::isfinite(duration)))
    bad(fmt::format("averaging time {} must be a finite time > 0 s", duration));
  if (!(interval >= 0 && std::isfinite(interval)))
    bad(fmt::format("re-orthonormalisation interval {} must be >= 0 s (0: adaptive)", interval));
  if (!(max_interval > 0 && std::isfinite(max_interval)))
    bad(fmt::format("largest re-orthonormalisation interval {} must be > 0 s", max_interval));
  if (!(max_contraction > 2 && std::isfinite(max_contraction)))
    bad(fmt::format("largest contraction per interval {} must be > 2", max_contraction));
  if (blocks < 2) bad(fmt::format("number of blocks {} must be >= 2", blocks));
  if (!(running_every >= 0 && std::isfinite(running_every)))
    bad(fmt::format("running-estimate spacing {} must be >= 0 s", running_every));
  if (!(zero_tolerance > 0 && std::isfinite(zero_tolerance)))
    bad(fmt::format("zero tolerance {} must be > 0 (1/s)", zero_tolerance));
  if (!(tangent_tolerance == 0 || tangent_tolerance >= 1) || !std::isfinite(tangent_tolerance))
    bad(fmt::format("tangent tolerance factor {} must be >= 1 (0: the integrator's default)",
                    tangent_tolerance));
  limits::check_limit(transient + align + duration, limits::kMaxLyapunovSeconds,
                      fmt::format("transient {} s + alignment {} s + averaging time {} s",
                                  transient, align, duration),
                      "s of simulated time", "one average; the standard error falls only as "
                      "1/sqrt(duration)");
  if (running_every > 0)
    limits::check_limit(duration / running_every, limits::kMaxTrackSamples,
                        fmt::format("averaging time {} s at running-estimate spacing {} s",
                                    duration, running_every),
                        "running-estimate rows", "a larger spacing");
  VariationalFlowOptions(integrator, error_control).validate();
}

Mat random_orthonormal(int dim, int k, std::uint64_t seed) {
  if (dim < 1 || k < 1 || k > dim)
    throw InputError(fmt::format("cannot draw {} orthonormal vectors in dimension {}", k, dim));
  Random rng(seed);
  Mat A(dim, k);
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i) A(i, j) = rng.normal();
  Eigen::HouseholderQR<Mat> qr(A);
  return qr.householderQ() * Mat::Identity(dim, k);
}

double kaplan_yorke_dimension(const std::vector<double>& lam) {
  double s = 0;
  for (std::size_t j = 0; j < lam.size(); ++j) {
    if (s + lam[j] < 0) return static_cast<double>(j) + s / std::abs(lam[j]);
    s += lam[j];
  }
  // Volumes do not contract within the computed exponents.
  return static_cast<double>(lam.size());
}

SpectrumVerdict classify_spectrum(const std::vector<double>& lam,
                                  const std::vector<double>& band, bool full_spectrum, int dim) {
  SpectrumVerdict v;
  bool negative_seen = false;
  for (std::size_t i = 0; i < lam.size(); ++i) {
    if (std::abs(lam[i]) <= band[i]) ++v.zero;
    else if (lam[i] > 0) ++v.positive;
    else negative_seen = true;
  }
  v.rule = "an exponent counts as zero when |lambda| <= max(zero tolerance, 3 standard errors); "
           "any positive: chaos; else one zero: limit cycle, two or more: torus, none: "
           "equilibrium";
  // A positive exponent decides chaos from a partial spectrum; anything else
  // needs a negative one, past the last zero.
  if (!full_spectrum && !negative_seen && v.positive == 0) {
    v.verdict = "undetermined";
    v.rule += fmt::format("; only {} of {} exponents computed and none is nonzero", lam.size(),
                          dim);
    return v;
  }
  if (v.positive > 1) v.verdict = "hyperchaos";
  else if (v.positive == 1) v.verdict = "chaos";
  else if (v.zero == 0) v.verdict = "equilibrium";
  else if (v.zero == 1) v.verdict = "limit cycle";
  else if (v.zero == 2) v.verdict = "torus";
  else v.verdict = fmt::format("torus T{}", v.zero);
  return v;
}

namespace {

void add(IntegratorStats& a, const IntegratorStats& b) {
  a.steps += b.steps;
  a.rhs_evals += b.rhs_evals;
  a.jac_evals += b.jac_evals;
  a.error_test_failures += b.error_test_failures;
}

// QR of the evolved tangent vectors with a positive diagonal of R.
struct Reorthonormalised {
  Mat Q;
  Vec log_r;
  double log_contraction = 0;  // max_i log(|V_i| / R_ii)
};

// The error message names the time t; formatted only on failure (this runs
// thousands of times per spectrum).
template <class QR>
Reorthonormalised reorthonormalise_with(const QR& qr, const Mat& V, double t) {
  const Eigen::Index n = V.rows(), k = V.cols();
  Reorthonormalised out;
  using Square = typename QR::MatrixType;
  if constexpr (Square::RowsAtCompileTime != Eigen::Dynamic) out.Q = Square(qr.householderQ());
  else out.Q = qr.householderQ() * Mat::Identity(n, k);
  out.log_r.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double r = qr.matrixQR()(i, i);
    if (!(std::abs(r) > 0) || !std::isfinite(r))
      throw NumericalError(fmt::format(
          "tangent vector {} collapsed at t = {:.10g} (R_ii = {}); shorten the interval", i + 1,
          t, r));
    if (r < 0) out.Q.col(i) = -out.Q.col(i);
    out.log_r[i] = std::log(std::abs(r));
    out.log_contraction = std::max(out.log_contraction, std::log(V.col(i).norm()) - out.log_r[i]);
  }
  return out;
}

// The three-neuron network's full spectrum on a fixed-size QR, which runs at
// every interval: no heap, and Q formed without the general product.
Reorthonormalised reorthonormalise(const Mat& V, double t) {
  if (V.rows() == 9 && V.cols() == 9)
    return reorthonormalise_with(Eigen::HouseholderQR<Eigen::Matrix<double, 9, 9>>(V), V, t);
  return reorthonormalise_with(Eigen::HouseholderQR<Mat>(V), V, t);
}

}  // namespace

LyapunovResult lyapunov_spectrum(const Model& m, ConstVecRef x0, const LyapunovOptions& o) {
  o.validate();
  m.check_state(x0, "initial state");
  const int n = m.dim();
  const int k = o.exponents == 0 ? n : o.exponents;
  if (k > n)
    throw InputError(fmt::format("{} exponents requested; model '{}' has only {}", k, m.name(), n));

  LyapunovResult res;
  Vec x = x0;
  double t = 0;
  if (o.transient > 0) {
    IntegratorOptions io = o.integrator;
    auto integ = make_integrator(m, io);
    integ->reset(0.0, x);
    integ->advance(o.transient);
    x = integ->state();
    t = o.transient;
    add(res.stats, integ->stats());
  }

  VariationalFlowOptions fo;
  fo.integrator = o.integrator;
  fo.divergence = true;
  fo.error_control = o.error_control;
  fo.tangent_tolerance = o.tangent_tolerance > 0        ? o.tangent_tolerance
                         : is_cvode(o.integrator.method) ? 1.0
                         : o.error_control == ErrorControl::StateAndTangentColumns ? 100.0
                         : o.integrator.method == Method::Rkf78                    ? 50.0
                                                                                   : 20.0;
  fo.first_step = 1e-4;  // the controller finds its step within a few steps
  fo.keep_step_size = true;  // every interval continues the one trajectory
  VariationalFlow flow(m, fo);
  Mat Q = random_orthonormal(n, k, o.seed);
  const bool adaptive = o.interval == 0;
  const double log_target = std::log(o.max_contraction);
  // Adaptive start: short, grown by at most 2x per interval.
  double h = adaptive ? std::min(o.max_interval, 0.01) : o.interval;

  const double block_len = o.duration / o.blocks;
  Mat block_sum = Mat::Zero(k, o.blocks);
  double div_sum = 0;
  const double t_avg0 = t + o.align, t_end = t_avg0 + o.duration;
  double next_running = o.running_every;
  int progress_done = -1;
  auto report_progress = [&](double tt) {
    if (!o.progress) return;
    const int pct = static_cast<int>(100.0 * (tt - (t_avg0 - o.align)) / (o.align + o.duration));
    if (pct > progress_done) {
      progress_done = pct;
      o.progress(std::min(1.0, pct / 100.0));
    }
  };

  // Intervals end exactly on the boundaries of the alignment phase (block
  // -1) and of the averaging blocks, so each interval lies in one block and
  // no boundary is missed to round-off.
  int block = o.align > 0 ? -1 : 0;
  auto block_end = [&](int b) {
    return b < 0 ? t_avg0 : b + 1 == o.blocks ? t_end : t_avg0 + (b + 1) * block_len;
  };
  while (block < o.blocks) {
    const double boundary = block_end(block);
    double stop = std::min(t + h, boundary);
    if (boundary - stop < 1e-6 * h) stop = boundary;  // no sliver interval
    flow.reset(t, x, Q);
    flow.advance(stop);
    auto qr = reorthonormalise(flow.tangents(), stop);
    if (adaptive) {
      const double len = stop - t;
      const double lc = std::max(qr.log_contraction, 1e-3);
      // Too much contraction: the cancellation may have eaten the small
      // R_ii. Redo the interval shorter.
      if (lc > 1.5 * log_target && len > 1e-6) {
        h = std::min(o.max_interval, len * std::max(0.25, log_target / lc));
        continue;
      }
      // An interval cut short by a boundary says little about the next one.
      if (len >= 0.999 * h) h = std::min(o.max_interval, len * std::clamp(log_target / lc, 0.25, 2.0));
    }
    if (block >= 0) {
      block_sum.col(block) += qr.log_r;
      div_sum += flow.divergence_integral();
      ++res.intervals;
      if (o.running_every > 0 && stop - t_avg0 >= next_running * (1 - 1e-12)) {
        LyapunovRunningPoint p;
        p.t = stop - t_avg0;
        const Vec est = block_sum.rowwise().sum() / p.t;
        p.exponents.assign(est.data(), est.data() + k);
        res.running.push_back(std::move(p));
        while (next_running <= stop - t_avg0) next_running += o.running_every;
      }
    }
    x = flow.state();
    Q = std::move(qr.Q);
    t = stop;
    if (stop == boundary) ++block;
    report_progress(t);
  }
  add(res.stats, flow.stats());
  if (o.running_every > 0 && (res.running.empty() || res.running.back().t < o.duration * (1 - 1e-12))) {
    const Vec est = block_sum.rowwise().sum() / o.duration;
    res.running.push_back({o.duration, std::vector<double>(est.data(), est.data() + k)});
  }

  res.duration = o.duration;
  res.mean_interval = o.duration / static_cast<double>(std::max<long>(1, res.intervals));
  res.final_state = x;
  res.exponents.resize(k);
  res.standard_errors.resize(k);
  for (int i = 0; i < k; ++i) {
    const Vec means = block_sum.row(i).transpose() / block_len;
    const double mean = means.mean();
    res.exponents[i] = block_sum.row(i).sum() / o.duration;
    const double var = (means.array() - mean).square().sum() / (o.blocks - 1);
    res.standard_errors[i] = std::sqrt(var / o.blocks);
    res.sum += res.exponents[i];
  }
  res.mean_divergence = div_sum / o.duration;
  res.full_spectrum = k == n;
  res.nearest_zero = 0;
  for (int i = 1; i < k; ++i)
    if (std::abs(res.exponents[i]) < std::abs(res.exponents[res.nearest_zero]))
      res.nearest_zero = i;

  // Derived numbers on the spectrum sorted descending, with the exponents
  // inside the zero band set to zero: a limit cycle's computed zero exponent
  // is ±O(1/T), and its sign must not flip the Kaplan-Yorke dimension by one.
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return res.exponents[a] > res.exponents[b]; });
  std::vector<double> sorted(k), band(k), cleaned(k);
  for (int i = 0; i < k; ++i) {
    sorted[i] = res.exponents[order[i]];
    band[i] = std::max(o.zero_tolerance, 3.0 * res.standard_errors[order[i]]);
    cleaned[i] = std::abs(sorted[i]) <= band[i] ? 0.0 : sorted[i];
  }
  const auto v = classify_spectrum(sorted, band, res.full_spectrum, n);
  res.positive = v.positive;
  res.zero = v.zero;
  res.verdict = v.verdict;
  res.verdict_rule = v.rule;
  res.kaplan_yorke = kaplan_yorke_dimension(cleaned);
  if (!res.full_spectrum && res.kaplan_yorke == k) res.kaplan_yorke = NAN;
  return res;
}

}  // namespace stsp
