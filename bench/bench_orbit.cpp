// The C1 limit cycle with its Floquet multipliers at rtol 1e-10, from the
// preset's default start (transient included), the same work
// bench/orbit_scipy.py does in SciPy, and its parts.
#include <benchmark/benchmark.h>

#include "stsp/model/factory.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/model/presets.hpp"

namespace {

std::unique_ptr<stsp::Model> c1() {
  return stsp::make_model("stsp", stsp::select_presets(stsp::load_presets(), "C1").at(0).apply());
}

// Transient (Dopri5: settling and the section's window at rtol 1e-6, the
// returns at 1e-9) + shooting with Ceres (variational equations on RKF78 or
// Dopri5, or CVODES sensitivities, rtol 1e-10) + Floquet multipliers.
void BM_OrbitFloquetC1(benchmark::State& state, stsp::Method method) {
  const auto m = c1();
  stsp::OrbitOptions o;
  o.shooting.integrator.method = method;
  double period = 0, trivial = 0;
  int iterations = 0;
  for (auto _ : state) {
    const auto tr = stsp::detect_oscillation(*m, m->default_initial_state(), o.transient);
    const auto orbit = stsp::shoot(*m, tr.x, tr.period, o.shooting);
    if (!orbit.converged) {
      state.SkipWithError(orbit.message.c_str());
      break;
    }
    const auto fl = stsp::floquet_analysis(*m, orbit.x0(), orbit.period, orbit.monodromy_factors);
    benchmark::DoNotOptimize(fl.multipliers.data());
    period = orbit.period;
    trivial = fl.trivial_distance;
    iterations = orbit.iterations;
  }
  state.counters["period"] = period;
  state.counters["mu_trivial_err"] = trivial;
  state.counters["iterations"] = iterations;
}
BENCHMARK_CAPTURE(BM_OrbitFloquetC1, rkf78, stsp::Method::Rkf78)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OrbitFloquetC1, dopri5, stsp::Method::Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OrbitFloquetC1, bdf, stsp::Method::Bdf)->Unit(benchmark::kMillisecond);

// The parts: the transient alone and one period with the monodromy.
void BM_TransientC1(benchmark::State& state) {
  const auto m = c1();
  const stsp::TransientOptions o;
  for (auto _ : state) {
    const auto tr = stsp::detect_oscillation(*m, m->default_initial_state(), o);
    benchmark::DoNotOptimize(tr.period);
  }
}
BENCHMARK(BM_TransientC1)->Unit(benchmark::kMillisecond);

void BM_MonodromyC1(benchmark::State& state, stsp::Method method) {
  const auto m = c1();
  const auto tr = stsp::detect_oscillation(*m, m->default_initial_state(), {});
  stsp::IntegratorOptions io = stsp::ShootingOptions::default_integrator();
  io.method = method;
  // The flow as shooting configures it (error control by integrator family).
  stsp::ShootingProblem shooting(*m, 1, io);
  stsp::VariationalFlow& flow = shooting.flow();
  const stsp::Mat identity = stsp::Mat::Identity(m->dim(), m->dim());
  for (auto _ : state) {
    flow.reset(0.0, tr.x, identity);
    flow.advance(tr.period);
    benchmark::DoNotOptimize(flow.tangents().data());
  }
}
BENCHMARK_CAPTURE(BM_MonodromyC1, rkf78, stsp::Method::Rkf78)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MonodromyC1, dopri5, stsp::Method::Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MonodromyC1, bdf, stsp::Method::Bdf)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MonodromyC1, adams, stsp::Method::Adams)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
