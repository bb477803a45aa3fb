// Simulated seconds per CPU second of the closed loop (C1 on open ground;
// chaos-U4 in the maze, as in the paper's maze run), and, as the in-process
// baseline, the same physics with the controller off (targets held, the
// sphere rolling from a push). bench/bench_robot.py prints the real-time
// factors and their ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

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

// bench/bench_robot.py counts the instructions of this function under
// valgrind (--toggle-collect=*run_world*): keep the name.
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
// cost is what the loop adds to it. replay_of() gives the loop's
// configuration with its forces recorded.
WorldConfig replay_of(WorldConfig c) {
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
  return c;
}

void run_replay(benchmark::State& state, const WorldConfig& c) {
  run_world(state, replay_of(c));
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Seconds {
  double cpu, wall;
};

// CPU and wall seconds of one 10 s run of the world.
Seconds timed_run(const WorldConfig& c) {
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  World w(c);
  while (w.time() < kSimulated - 1e-12) w.step();
  benchmark::DoNotOptimize(w.robot(0).position);
  return {cpu_seconds() - c0,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count()};
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The closed loop and its replay interleaved in one process: every
// iteration runs one of each, in alternating order, so that both see the
// same drift of this shared machine's speed, and the ratio of each pair is
// one sample of what the loop costs over its physics. Counters (not
// averaged: one repetition): the medians of both runs' CPU times, and the
// median, quartiles and extremes of the pairs' ratios loop / replay.
void run_paired(benchmark::State& state, const WorldConfig& loop) {
  const WorldConfig replay = replay_of(loop);
  std::vector<double> t_loop, t_replay, w_loop, w_replay, ratio;
  for (auto _ : state) {
    const bool loop_first = t_loop.size() % 2 == 0;
    const Seconds a = timed_run(loop_first ? loop : replay);
    const Seconds b = timed_run(loop_first ? replay : loop);
    const Seconds& l = loop_first ? a : b;
    const Seconds& r = loop_first ? b : a;
    t_loop.push_back(l.cpu);
    t_replay.push_back(r.cpu);
    w_loop.push_back(l.wall);
    w_replay.push_back(r.wall);
    ratio.push_back(l.cpu / r.cpu);
  }
  state.counters["loop_cpu_s"] = quantile(t_loop, 0.5);
  state.counters["replay_cpu_s"] = quantile(t_replay, 0.5);
  state.counters["loop_wall_s"] = quantile(w_loop, 0.5);
  state.counters["replay_wall_s"] = quantile(w_replay, 0.5);
  state.counters["ratio_median"] = quantile(ratio, 0.5);
  state.counters["ratio_q1"] = quantile(ratio, 0.25);
  state.counters["ratio_q3"] = quantile(ratio, 0.75);
  state.counters["ratio_min"] = quantile(ratio, 0.0);
  state.counters["ratio_max"] = quantile(ratio, 1.0);
  state.counters["pairs"] = static_cast<double>(ratio.size());
}

constexpr int kPairs = 24;

void BM_OpenGroundPaired(benchmark::State& state) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  run_paired(state, c);
}
BENCHMARK(BM_OpenGroundPaired)->Iterations(kPairs)->Unit(benchmark::kMillisecond);

void BM_MazePaired(benchmark::State& state) {
  WorldConfig c;
  c.layout = load_maze(default_maze_path());
  c.robots.front().network = preset("chaos-U4");
  run_paired(state, c);
}
BENCHMARK(BM_MazePaired)->Iterations(kPairs)->Unit(benchmark::kMillisecond);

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
