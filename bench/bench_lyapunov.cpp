// The full Lyapunov spectrum of C1 with the defaults of `stsp lyapunov`
// (100 s transient, 20 s alignment, 1000 s averaging, rtol 1e-8, atol 1e-10,
// RKF78, tangent vectors at 50x the state's tolerances), the run
// bench/lyapunov_scipy.py repeats in SciPy; the same for Lorenz; and, for
// comparison, Dopri5 with its default control (tangents at 20x: the default
// before RKF78), the strict one (tangents as strictly controlled as the
// state: the reference of the spectrum), the state-only control, and the
// state+columns control (tangent entries against their column's size, at
// 100x). The 100 s averaging is the quick mode's job (bench/run_all.sh
// --quick).
#include <benchmark/benchmark.h>

#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"

namespace {

enum class Control { Default, Strict, StateOnly, Columns };

void run(benchmark::State& state, const stsp::Model& m, stsp::Method method, double duration,
         Control control) {
  stsp::LyapunovOptions o;
  o.integrator.method = method;
  o.duration = duration;
  if (control == Control::Strict) o.tangent_tolerance = 1.0;
  if (control == Control::StateOnly) o.error_control = stsp::ErrorControl::State;
  if (control == Control::Columns) o.error_control = stsp::ErrorControl::StateAndTangentColumns;
  stsp::LyapunovResult r;
  for (auto _ : state) {
    r = stsp::lyapunov_spectrum(m, m.default_initial_state(), o);
    benchmark::DoNotOptimize(r.exponents.data());
  }
  for (std::size_t i = 0; i < r.exponents.size(); ++i)
    state.counters["lambda" + std::to_string(i + 1)] = r.exponents[i];
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["intervals"] = static_cast<double>(r.intervals);
  state.counters["rejected"] = static_cast<double>(r.stats.error_test_failures);
  state.counters["rhs"] = static_cast<double>(r.stats.rhs_evals);
}

void BM_LyapunovC1(benchmark::State& state, stsp::Method method, double duration,
                   Control control) {
  const auto m =
      stsp::make_model("stsp", stsp::select_presets(stsp::load_presets(), "C1").at(0).apply());
  run(state, *m, method, duration, control);
}
BENCHMARK_CAPTURE(BM_LyapunovC1, rkf78_1000s, stsp::Method::Rkf78, 1000.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, rkf78_100s, stsp::Method::Rkf78, 100.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_1000s, stsp::Method::Dopri5, 1000.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_strict_1000s, stsp::Method::Dopri5, 1000.0,
                  Control::Strict)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_state_only_1000s, stsp::Method::Dopri5, 1000.0,
                  Control::StateOnly)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_columns_1000s, stsp::Method::Dopri5, 1000.0,
                  Control::Columns)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_100s, stsp::Method::Dopri5, 100.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
// CVODE restarts at every QR; one short run shows its cost per model second.
BENCHMARK_CAPTURE(BM_LyapunovC1, adams_100s, stsp::Method::Adams, 100.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_LyapunovC1, bdf_100s, stsp::Method::Bdf, 100.0, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_LyapunovLorenz(benchmark::State& state, stsp::Method method, Control control) {
  const stsp::Lorenz m;
  run(state, m, method, 1000.0, control);
}
BENCHMARK_CAPTURE(BM_LyapunovLorenz, rkf78_1000s, stsp::Method::Rkf78, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovLorenz, dopri5_1000s, stsp::Method::Dopri5, Control::Default)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovLorenz, dopri5_strict_1000s, stsp::Method::Dopri5, Control::Strict)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
