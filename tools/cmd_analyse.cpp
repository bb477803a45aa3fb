// `stsp analyse`: the main job, one row per parameter set with what the
// toolkit can say about it. Columns are added here as analyses land.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/signal/period.hpp"

namespace stsp::cli {

namespace {

struct AnalyseOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  double transient = 30.0, window = 30.0;
  double lyapunov_duration = 200.0;  // 0: no Lyapunov columns
};

// Leading Lyapunov exponent and verdict, by the fast (Dopri5) tangent flow
// at the `stsp lyapunov` defaults except the shorter averaging time.
struct LyapunovColumns {
  Cell leading, leading_se, verdict;
};

LyapunovColumns lyapunov_columns(const Model& m, double duration) {
  LyapunovColumns c;
  if (duration <= 0) return c;
  LyapunovOptions lo;
  lo.integrator.method = Method::Dopri5;
  lo.duration = duration;
  try {
    const auto r = lyapunov_spectrum(m, m.default_initial_state(), lo);
    c.leading = r.exponents.front();
    c.leading_se = r.standard_errors.front();
    c.verdict = r.verdict;
  } catch (const NumericalError& e) {
    c.verdict = fmt::format("failed: {}", e.what());
  }
  return c;
}

// Oscillation estimate from a sampled run: the upward crossings of x_1
// through the middle of its range (the robot summary's estimate) give the
// return times.
struct SimulationSummary {
  double x_range = 0, period = NAN, period_jitter = NAN;
  std::string order;
};

SimulationSummary summarise(const Model& m, double transient, double window,
                            const IntegratorOptions& io) {
  auto integ = make_integrator(m, io);
  integ->reset(0.0, m.default_initial_state());
  integ->advance(transient);
  const Trajectory tr = integrate_grid(m, integ->state(), transient, transient + window, 1e-3, io);
  SimulationSummary s;
  const auto x1 = tr.x.row(0);
  s.x_range = x1.maxCoeff() - x1.minCoeff();
  const std::vector<double> v(x1.begin(), x1.end());
  const signal::PeriodEstimate pe = signal::crossing_period(tr.t, v);
  if (!std::isfinite(pe.period)) return s;
  s.period = pe.period;
  s.period_jitter = pe.jitter;
  // Order of the neurons' peaks within the last full cycle.
  const double t_b = pe.last_crossing, t_a = t_b - pe.period;
  const int n = m.units() > 0 ? m.units() : 1;
  std::vector<std::pair<double, int>> peaks;
  for (int i = 0; i < n; ++i) {
    double best = -INFINITY, tbest = 0;
    for (Eigen::Index k = 0; k < x1.size(); ++k)
      if (tr.t[k] >= t_a && tr.t[k] < t_b && tr.x(i, k) > best) {
        best = tr.x(i, k);
        tbest = tr.t[k];
      }
    peaks.emplace_back(tbest, i + 1);
  }
  std::sort(peaks.begin(), peaks.end());
  for (const auto& [t, i] : peaks) s.order += (s.order.empty() ? "" : "-") + std::to_string(i);
  return s;
}

void run_analyse(const AnalyseOptions& o) {
  if (!(o.lyapunov_duration >= 0))
    throw InputError(fmt::format("--lyapunov-duration {} must be >= 0 s", o.lyapunov_duration));
  if (!(o.transient >= 0 && o.window > 1))
    throw InputError(fmt::format("--transient {} must be >= 0 and --window {} > 1 s", o.transient,
                                 o.window));
  auto cases = o.model.resolve(true);
  const auto io = o.integrator.resolve();
  const Format f = o.output.resolve_format();
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f,
                {"set", "umax", "w0", "z0", "paper_mode", "sim_period_s", "period_jitter",
                 "x1_range", "peak_order", "static_x1_range", "lyap_leading", "lyap_leading_se",
                 "lyap_verdict", "orbit_kind", "orbit_period_s", "mu_trivial_err", "mu_lead_abs",
                 "orbit_stability", "orbit_symmetry"},
                o.output.precision);
  for (auto& c : cases) {
    const auto s = summarise(*c.model, o.transient, o.window, io);
    Cell static_range;
    if (c.model->name() == "stsp") {
      StspParameters q = c.params;
      q.static_synapses = true;
      static_range = summarise(*make_model("stsp", q), o.transient, o.window, io).x_range;
    }
    auto num = [](double v) -> Cell { return std::isfinite(v) ? Cell(v) : Cell(); };
    const auto ly = lyapunov_columns(*c.model, o.lyapunov_duration);
    // The attractor from the default start, by shooting (stsp orbit's defaults).
    const AttractorResult a = find_attractor(*c.model, c.model->default_initial_state(), {});
    const bool cyc = a.kind == AttractorKind::Cycle, eq = a.kind == AttractorKind::Equilibrium;
    const auto& fl = a.floquet;
    const std::string kind = a.kind == AttractorKind::Failed || a.kind == AttractorKind::Unresolved
                                 ? attractor_kind_name(a.kind) + ": " + a.message
                                 : attractor_kind_name(a.kind);
    w.row({c.label, c.model->name() == "stsp" ? Cell(c.params.umax) : Cell(),
           c.model->name() == "stsp" ? Cell(c.params.w0) : Cell(),
           c.model->name() == "stsp" ? Cell(c.params.z0) : Cell(),
           c.preset ? Cell(c.preset->ground_mode) : Cell(), num(s.period), num(s.period_jitter),
           s.x_range, s.order, static_range, ly.leading, ly.leading_se, ly.verdict, kind,
           cyc ? Cell(a.orbit.period) : Cell(),
           cyc ? Cell(fl.trivial_distance) : Cell(),
           cyc && fl.leading >= 0 ? Cell(fl.modulus[fl.leading]) : Cell(),
           cyc  ? Cell(stability_name(fl.stability))
           : eq ? Cell(stability_name(a.equilibrium.spectrum.stability))
                : Cell(),
           cyc ? Cell(a.character.symmetry) : eq ? Cell(a.equilibrium.symmetry.fixed_by) : Cell()});
  }
  w.finish();
  out.commit();
}

}  // namespace

void register_analyse(CLI::App& root) {
  auto opts = std::make_shared<AnalyseOptions>();
  auto* sub = root.add_subcommand(
      "analyse", "analysis table of parameter sets (the main job): --preset all");
  opts->model.add_to(*sub, true);
  opts->integrator.add_to(*sub);
  opts->output.add_to(*sub);
  sub->add_option("--transient", opts->transient, "transient discarded [s]")->capture_default_str();
  sub->add_option("--window", opts->window, "simulated window analysed [s]")->capture_default_str();
  sub->add_option("--lyapunov-duration", opts->lyapunov_duration,
                  "averaging time of the Lyapunov columns [s] (0: skip them)")
      ->capture_default_str();
  sub->callback([opts] { run_analyse(*opts); });
}

}  // namespace stsp::cli
