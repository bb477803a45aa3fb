// The C1 rotating wave's z0 branch by collocation: down to its Hopf end and
// up through its fold of cycles to period 20, every special point located
// (AUTO-07p, NTST 100: 2.4 s down and 1.75 s up on this kind of machine).
// The start orbit is found once, outside the timed loop.
#include <benchmark/benchmark.h>

#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/orbit/attractor.hpp"

namespace {

struct Start {
  std::unique_ptr<stsp::Model> model;
  stsp::Vec x0;
  double period = 0;
};

const Start& c1() {
  static const Start s = [] {
    Start st;
    st.model =
        stsp::make_model("stsp", stsp::select_presets(stsp::load_presets(), "C1").at(0).apply());
    const auto a = stsp::find_attractor(*st.model, st.model->default_initial_state(), {});
    st.x0 = a.orbit.x0();
    st.period = a.orbit.period;
    return st;
  }();
  return s;
}

// target: the z0 to head for; max_period: where the up branch ends.
// symmetry: collocate 1/3 of the rotating wave (true) or the whole period
// on a fixed mesh of 100 intervals, as AUTO's NTST 100 (false).
void BM_C1Branch(benchmark::State& state, double target, double max_period, bool symmetry) {
  const Start& s = c1();
  stsp::CycleContinuationOptions o;
  o.base.parameter = "z0";
  o.base.target = target;
  o.max_period = max_period;
  if (!symmetry) {
    o.use_symmetry = false;
    o.intervals = o.max_intervals = 100;
    o.mesh_tolerance = 1.0;
  }
  stsp::CycleBranch br;
  for (auto _ : state) {
    br = stsp::continue_cycle(*s.model, s.x0, s.period, o);
    if (!br.completed) {
      state.SkipWithError(br.status.c_str());
      break;
    }
    benchmark::DoNotOptimize(br.points.data());
  }
  state.counters["steps"] = br.steps;
  state.counters["points"] = static_cast<double>(br.points.size());
  state.counters["special"] = static_cast<double>(br.special.size());
  state.counters["jacobians"] = br.factorizations;
  state.counters["intervals"] = br.intervals * br.symmetry_order;
  state.counters["end_z0"] = br.points.back().p;
}
BENCHMARK_CAPTURE(BM_C1Branch, down_to_hopf, 150.0, INFINITY, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_C1Branch, up_to_period_20, 1500.0, 20.0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_C1Branch, down_full_ntst100, 150.0, INFINITY, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_C1Branch, up_full_ntst100, 1500.0, 20.0, false)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
