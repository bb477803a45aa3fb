#include "stsp/pipeline/analyse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/orbit/character.hpp"
#include "stsp/signal/period.hpp"

namespace stsp {

void SetAnalysisOptions::validate() const {
  integrator.validate();
  if (!(lyapunov_duration >= 0 && std::isfinite(lyapunov_duration)))
    throw InputError(fmt::format("--lyapunov-duration {} must be >= 0 s", lyapunov_duration));
  if (!(transient >= 0 && std::isfinite(transient) && window > 1 && std::isfinite(window)))
    throw InputError(
        fmt::format("--transient {} must be >= 0 and --window {} > 1 s", transient, window));
}

SimulatedRun simulated_run(const Model& m, double transient, double window,
                           const IntegratorOptions& io) {
  auto integ = make_integrator(m, io);
  integ->reset(0.0, m.default_initial_state());
  integ->advance(transient);
  const Trajectory tr = integrate_grid(m, integ->state(), transient, transient + window, 1e-3, io);
  SimulatedRun s;
  const auto x1 = tr.x.row(0);
  s.x_range = x1.maxCoeff() - x1.minCoeff();
  const std::vector<double> v(x1.begin(), x1.end());
  const signal::PeriodEstimate pe = signal::crossing_period(tr.t, v);
  if (!std::isfinite(pe.period)) return s;
  s.period = pe.period;
  s.period_jitter = pe.jitter;
  // Order of the units' maxima within the last full cycle.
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
    peaks.emplace_back(tbest, i);
  }
  std::sort(peaks.begin(), peaks.end());
  std::vector<int> order;
  for (const auto& [t, i] : peaks) order.push_back(i);
  s.peak_order = peak_order_text(order);
  return s;
}

SetAnalysis analyse_set(const Model& m, const StspParameters* stsp_params,
                        const SetAnalysisOptions& o) {
  o.validate();
  SetAnalysis a;
  a.run = simulated_run(m, o.transient, o.window, o.integrator);
  if (stsp_params) {
    StspParameters q = *stsp_params;
    q.static_synapses = true;
    a.has_static = true;
    a.static_x_range = simulated_run(*make_model("stsp", q), o.transient, o.window, o.integrator).x_range;
  }
  if (o.lyapunov_duration > 0) {
    // `stsp lyapunov`'s defaults (Dopri5 tangent flow) but a shorter average.
    LyapunovOptions lo;
    lo.integrator.method = Method::Dopri5;
    lo.duration = o.lyapunov_duration;
    try {
      const auto r = lyapunov_spectrum(m, m.default_initial_state(), lo);
      a.has_lyapunov = true;
      a.lambda1 = r.exponents.front();
      a.lambda1_se = r.standard_errors.front();
      a.verdict = r.verdict;
    } catch (const NumericalError& e) {
      a.lyapunov_status = fmt::format("failed: {}", e.what());
    }
  }
  a.attractor = find_attractor(m, m.default_initial_state(), OrbitOptions{});
  return a;
}

}  // namespace stsp
