// Simulated seconds per CPU second of the closed loop (C1 on open ground;
// chaos-U4 in the maze, as in the paper's maze run), and, as the in-process
// baseline, the same physics with the controller off (targets held, the
// sphere rolling from a push). bench/bench_robot.py prints the real-time
// factors and their ratios.
#include <benchmark/benchmark.h>

#include "stsp/model/presets.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/summary.hpp"
#include "stsp/robot/world.hpp"

namespace {

using namespace stsp::robot;

constexpr double kSimulated = 10.0;  // seconds of simulated time per iteration

stsp::StspParameters preset(const char* name) {
  return stsp::select_presets(stsp::load_presets(), name).at(0).apply();
}

void run_world(benchmark::State& state, const WorldConfig& c) {
  long steps = 0;
  for (auto _ : state) {
    World w(c);
    while (w.time() < kSimulated - 1e-12) w.step();
    steps = w.steps();
    benchmark::DoNotOptimize(w.robot(0).position);
  }
  // Rates are per CPU second (Google Benchmark's default clock): the machine
  // is shared, so wall-clock time would measure the neighbours.
  state.counters["realtime_factor"] =
      benchmark::Counter(kSimulated * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_OpenGroundC1(benchmark::State& state) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  run_world(state, c);
}
BENCHMARK(BM_OpenGroundC1)->Unit(benchmark::kMillisecond);

// The closed loop's largest Lyapunov exponent over the same 10 s (a second
// world beside the first, renormalised every second): its cost against
// BM_OpenGroundC1's.
void BM_OpenGroundC1Lyapunov(benchmark::State& state) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  for (auto _ : state) {
    World w(c);
    ClosedLoopLyapunov lyap(w, ClosedLoopLyapunovOptions{});
    RunOptions ro;
    ro.after_step = [&](const World& x) { lyap.after_step(x); };
    run(w, kSimulated, ro);
    benchmark::DoNotOptimize(lyap.result().exponent);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(kSimulated * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OpenGroundC1Lyapunov)->Unit(benchmark::kMillisecond);

void BM_MazeChaosU4(benchmark::State& state) {
  WorldConfig c;
  c.layout = load_maze(default_maze_path());
  c.robots.front().network = preset("chaos-U4");
  run_world(state, c);
}
BENCHMARK(BM_MazeChaosU4)->Unit(benchmark::kMillisecond);

// The baseline of each closed loop: the same world driven by the slider forces
// the loop applied, recorded once before the timing, with the network and the
// sensors off. The physics is the loop's, bit for bit (test
// RobotLoop.ReplayedSliderForcesRepeatTheRunBitForBit), so the difference in
// cost is what the loop adds to it.
void run_replay(benchmark::State& state, WorldConfig c) {
  auto forces = std::make_shared<std::vector<std::array<double, 3>>>();
  {
    World loop(c);
    while (loop.time() < kSimulated - 1e-12) {
      loop.step();
      forces->push_back(loop.slider_forces(0));
    }
  }
  c.robots.front().controller = Controller::Replay;
  c.robots.front().replay_forces = forces;
  run_world(state, c);
}

void BM_OpenGroundReplay(benchmark::State& state) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  run_replay(state, c);
}
BENCHMARK(BM_OpenGroundReplay)->Unit(benchmark::kMillisecond);

void BM_MazeReplay(benchmark::State& state) {
  WorldConfig c;
  c.layout = load_maze(default_maze_path());
  c.robots.front().network = preset("chaos-U4");
  run_replay(state, c);
}
BENCHMARK(BM_MazeReplay)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
