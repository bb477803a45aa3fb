// The STSP right-hand side with its Jacobian, and a 100 s integration of C1
// at rtol 1e-10 (the same run bench/integrate_scipy.py does in SciPy).
#include <benchmark/benchmark.h>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"

namespace {

std::unique_ptr<stsp::Model> c1() {
  return stsp::make_model("stsp", stsp::select_presets(stsp::load_presets(), "C1").at(0).apply());
}

void BM_RhsAndJacobian(benchmark::State& state) {
  const auto m = c1();
  stsp::Vec x = m->default_initial_state(), f(m->dim());
  x.head(3) << 5.0, -3.0, 1.0;
  stsp::Mat J(m->dim(), m->dim());
  for (auto _ : state) {
    m->rhs(0.0, x, f);
    m->jacobian(0.0, x, J);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RhsAndJacobian);

void BM_IntegrateC1_100s(benchmark::State& state, stsp::Method method) {
  const auto m = c1();
  stsp::IntegratorOptions o;
  o.method = method;
  o.rtol = 1e-10;
  o.atol = 1e-10;
  long steps = 0;
  for (auto _ : state) {
    auto integ = stsp::make_integrator(*m, o);
    integ->reset(0.0, m->default_initial_state());
    integ->advance(100.0);
    benchmark::DoNotOptimize(integ->state().data());
    steps = integ->stats().steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK_CAPTURE(BM_IntegrateC1_100s, bdf, stsp::Method::Bdf)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateC1_100s, adams, stsp::Method::Adams)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateC1_100s, dopri5, stsp::Method::Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateC1_100s, rosenbrock4, stsp::Method::Rosenbrock4)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
