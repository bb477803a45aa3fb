// The full 9-exponent Lyapunov spectrum of C1 with the defaults of `stsp
// lyapunov` (100 s transient, 20 s alignment, 1000 s averaging, rtol 1e-8,
// atol 1e-10), and the same job with 100 s averaging, which
// bench/lyapunov_scipy.py repeats in SciPy.
#include <benchmark/benchmark.h>

#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"

namespace {

void BM_LyapunovC1(benchmark::State& state, stsp::Method method, double duration) {
  const auto m =
      stsp::make_model("stsp", stsp::select_presets(stsp::load_presets(), "C1").at(0).apply());
  stsp::LyapunovOptions o;
  o.integrator.method = method;
  o.duration = duration;
  stsp::LyapunovResult r;
  for (auto _ : state) {
    r = stsp::lyapunov_spectrum(*m, m->default_initial_state(), o);
    benchmark::DoNotOptimize(r.exponents.data());
  }
  for (std::size_t i = 0; i < r.exponents.size(); ++i)
    state.counters["lambda" + std::to_string(i + 1)] = r.exponents[i];
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["intervals"] = static_cast<double>(r.intervals);
}
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_1000s, stsp::Method::Dopri5, 1000.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_LyapunovC1, dopri5_100s, stsp::Method::Dopri5, 100.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
// CVODE restarts at every QR; one short run shows its cost per model second.
BENCHMARK_CAPTURE(BM_LyapunovC1, adams_100s, stsp::Method::Adams, 100.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_LyapunovC1, bdf_100s, stsp::Method::Bdf, 100.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
