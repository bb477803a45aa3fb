// Cost against the number of neurons N: `stsp simulate` (CVODE BDF with the
// dense LU or the Krylov solver), the leading Lyapunov exponents and the
// pieces of an orbit computation (the variational flow with the full
// monodromy, the Floquet multipliers of a formed monodromy), whole orbits on
// the dense and the matrix-free path, and one Newton iteration of each for
// any N. Every figure is
// per simulated second where time is simulated; bench/network_scaling.py
// fits the exponent of N and plots it.
#include <benchmark/benchmark.h>

#include "stsp/integrate/integrator.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/stsp_network.hpp"
#include "stsp/orbit/floquet.hpp"
#include "stsp/orbit/krylov_shooting.hpp"
#include "stsp/orbit/transient.hpp"
#include "stsp/orbit/shooting.hpp"

namespace {

// C1's parameters for any N (the command line's `--neurons N`).
stsp::IsolatedNetwork network(int n) {
  stsp::StspParameters p;
  p.n = n;
  return stsp::IsolatedNetwork(p);
}

void set_counters(benchmark::State& state, double simulated, const stsp::IntegratorStats& st) {
  state.counters["n"] = static_cast<double>(state.range(0));
  state.counters["simulated_s"] = simulated;
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["rhs_evals"] = static_cast<double>(st.rhs_evals);
  state.counters["linear_iterations"] = static_cast<double>(st.linear_iterations);
}

// `stsp simulate --neurons N --t-end T` with its defaults (BDF, rtol 1e-8,
// atol 1e-10, from the default start), without the output.
void BM_NetworkSimulate(benchmark::State& state, stsp::LinearSolver solver, double t_end) {
  const auto m = network(static_cast<int>(state.range(0)));
  stsp::IntegratorOptions o;
  o.linear_solver = solver;
  stsp::IntegratorStats st;
  for (auto _ : state) {
    auto integ = stsp::make_integrator(m, o);
    integ->reset(0.0, m.default_initial_state());
    integ->advance(t_end);
    benchmark::DoNotOptimize(integ->state().data());
    st = integ->stats();
  }
  set_counters(state, t_end, st);
}
BENCHMARK_CAPTURE(BM_NetworkSimulate, krylov, stsp::LinearSolver::Krylov, 1.0)
    ->Arg(3)->Arg(5)->Arg(7)->Arg(10)->Arg(20)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NetworkSimulate, dense, stsp::LinearSolver::Dense, 1.0)
    ->Arg(3)->Arg(5)->Arg(7)->Arg(10)->Arg(20)->Arg(30)->Arg(100)
    ->Unit(benchmark::kMillisecond);

// The k = 3 leading exponents over `duration` seconds after a 1 s transient
// (`stsp lyapunov --neurons N --exponents 3`), RKF78 (the default) or BDF.
void BM_NetworkLyapunov(benchmark::State& state, stsp::Method method, double duration) {
  const auto m = network(static_cast<int>(state.range(0)));
  stsp::LyapunovOptions o;
  o.exponents = 3;
  o.transient = 1.0;
  o.align = 0.0;
  o.duration = duration;
  o.integrator.method = method;
  stsp::LyapunovResult r;
  for (auto _ : state) {
    r = stsp::lyapunov_spectrum(m, m.default_initial_state(), o);
    benchmark::DoNotOptimize(r.exponents.data());
  }
  set_counters(state, o.transient + o.align + duration, r.stats);
  state.counters["lambda1"] = r.exponents.front();
}
BENCHMARK_CAPTURE(BM_NetworkLyapunov, rkf78, stsp::Method::Rkf78, 2.0)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);
// Dopri5 beside it: past a few neurons its 7 stage vectors, against RKF78's
// 13, cost less than RKF78's longer steps save.
BENCHMARK_CAPTURE(BM_NetworkLyapunov, dopri5, stsp::Method::Dopri5, 2.0)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);
// BDF carries the tangent vectors as CVODES sensitivities of the state with
// its divergence integral appended, a system without a structured Jacobian:
// dense LU, O(N^3).
BENCHMARK_CAPTURE(BM_NetworkLyapunov, bdf, stsp::Method::Bdf, 2.0)
    ->Arg(3)->Arg(10)->Arg(30)
    ->Unit(benchmark::kMillisecond);

// The state after a 1 s transient from the default start (BDF with the
// Krylov solver, linear in N), where the orbit benchmarks begin.
stsp::Vec after_transient(const stsp::Model& m) {
  stsp::IntegratorOptions warm;
  warm.linear_solver = stsp::LinearSolver::Krylov;
  auto integ = stsp::make_integrator(m, warm);
  integ->reset(0.0, m.default_initial_state());
  integ->advance(1.0);
  return integ->state();
}

// The orbit's variational flow: 1 s of phi(x0, t) with the full 3N x 3N
// monodromy (Dopri5, the shooting default), from the state after a 1 s
// transient.
void BM_NetworkMonodromy(benchmark::State& state) {
  const auto m = network(static_cast<int>(state.range(0)));
  const stsp::Vec x = after_transient(m);
  // The flow as shooting configures it.
  stsp::ShootingProblem shooting(m, 1, stsp::ShootingOptions::default_integrator());
  stsp::VariationalFlow& flow = shooting.flow();
  const stsp::Mat I = stsp::Mat::Identity(m.dim(), m.dim());
  long steps = 0;
  for (auto _ : state) {
    const long before = flow.stats().steps;
    flow.reset(0.0, x, I);
    flow.advance(1.0);
    steps = flow.stats().steps - before;
    benchmark::DoNotOptimize(flow.tangents().data());
  }
  state.counters["n"] = static_cast<double>(state.range(0));
  state.counters["simulated_s"] = 1.0;
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_NetworkMonodromy)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)
    ->Unit(benchmark::kMillisecond);

// Floquet multipliers of a formed 3N x 3N monodromy (Eigen's eigenvalues,
// O(N^3)); the matrix is the flow's over 1 s.
void BM_NetworkFloquet(benchmark::State& state) {
  const auto m = network(static_cast<int>(state.range(0)));
  const stsp::Vec x = m.default_initial_state();
  stsp::ShootingProblem shooting(m, 1, stsp::ShootingOptions::default_integrator());
  stsp::VariationalFlow& flow = shooting.flow();
  flow.reset(0.0, x, stsp::Mat::Identity(m.dim(), m.dim()));
  flow.advance(1.0);
  const stsp::Mat M = flow.tangents();
  for (auto _ : state) {
    const auto fl = stsp::floquet_analysis(m, x, 1.0, M);
    benchmark::DoNotOptimize(fl.multipliers.data());
  }
  state.counters["n"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_NetworkFloquet)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)
    ->Unit(benchmark::kMillisecond);

// Whole orbits from their transient guess to the converged orbit and its
// leading Floquet multipliers (`stsp orbit --neurons N` without the
// transient and the samples): the dense path (Ceres on the full monodromy,
// all multipliers by periodic QR) or the matrix-free one (Newton-GMRES, 6
// leading multipliers by Arnoldi), per period of the orbit. The orbits are
// the two known rotating waves of more than three neurons, started with
// neuron 1 active: N = 4 at w0 = 185.7, z0 = 150 and N = 10 at U_max = 3,
// w0 = 400, z0 = 74.4 (no periodic orbit of that family was found for
// N >= 30; the scaling in N is BM_NetworkNewtonStep's).
stsp::IsolatedNetwork orbit_network(int n) {
  stsp::StspParameters p;
  p.n = n;
  if (n == 4) {
    p.w0 = 185.7;
    p.z0 = 150.0;
  } else {
    p.umax = 3.0;
    p.w0 = 400.0;
    p.z0 = 74.4;
  }
  return stsp::IsolatedNetwork(p);
}

stsp::Vec one_active(const stsp::IsolatedNetwork& m) {
  stsp::Vec x = m.default_initial_state();
  for (int i = 0; i < m.n(); ++i) x[i] = i == 0 ? 10.0 : -5.0;
  return x;
}

void BM_NetworkOrbit(benchmark::State& state, stsp::ShootingPath path) {
  const auto m = orbit_network(static_cast<int>(state.range(0)));
  const auto tr = stsp::detect_oscillation(m, one_active(m), stsp::TransientOptions{});
  if (tr.kind != stsp::TransientKind::Cycle) {
    state.SkipWithError(("no cycle: " + tr.message).c_str());
    return;
  }
  const stsp::ShootingOptions so;
  stsp::KrylovOptions k;
  k.leading = 6;
  stsp::ShootingResult orbit;
  stsp::FloquetResult fl;
  for (auto _ : state) {
    if (path == stsp::ShootingPath::Dense) {
      orbit = stsp::shoot(m, tr.x, tr.period, so);
      if (orbit.converged)
        fl = stsp::floquet_analysis(m, orbit.x0(), orbit.period, orbit.monodromy_factors);
    } else {
      orbit = stsp::shoot_matrix_free(m, tr.x, tr.period, so, k);
      if (orbit.converged)
        fl = stsp::leading_floquet(m, orbit.x0(), orbit.period, so.integrator, k);
    }
    if (!orbit.converged) {
      state.SkipWithError(orbit.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(fl.multipliers.data());
  }
  state.counters["n"] = static_cast<double>(state.range(0));
  state.counters["simulated_s"] = orbit.period;
  state.counters["iterations"] = orbit.iterations;
  state.counters["products"] = static_cast<double>(orbit.products + fl.products);
  state.counters["steps"] = static_cast<double>(orbit.steps);
  state.counters["mu_trivial_err"] = fl.trivial_distance;
}
BENCHMARK_CAPTURE(BM_NetworkOrbit, dense, stsp::ShootingPath::Dense)
    ->Arg(4)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NetworkOrbit, krylov, stsp::ShootingPath::MatrixFree)
    ->Arg(4)->Arg(10)->Unit(benchmark::kMillisecond);

// One Newton iteration of shooting with a 1 s return time at C1's
// parameters for any N, from the state after a 1 s transient (not on an
// orbit: the cost of the iteration, not its outcome, is measured): the
// dense one (the variational flow with the full monodromy, one Ceres step)
// or the matrix-free one (GMRES on monodromy-vector products, each one
// integration with one tangent, plus the residuals of the line search).
// Per simulated second of the shooting span.
void BM_NetworkNewtonStep(benchmark::State& state, stsp::ShootingPath path) {
  const auto m = network(static_cast<int>(state.range(0)));
  const stsp::Vec x = after_transient(m);
  stsp::ShootingOptions so;
  so.max_iterations = 1;
  stsp::ShootingResult r;
  for (auto _ : state) {
    r = path == stsp::ShootingPath::Dense ? stsp::shoot(m, x, 1.0, so)
                                          : stsp::shoot_matrix_free(m, x, 1.0, so, {});
    benchmark::DoNotOptimize(r.residual_norm);
  }
  state.counters["n"] = static_cast<double>(state.range(0));
  state.counters["simulated_s"] = 1.0;
  state.counters["products"] = static_cast<double>(r.products);
  state.counters["evaluations"] = r.evaluations;
  state.counters["steps"] = static_cast<double>(r.steps);
}
BENCHMARK_CAPTURE(BM_NetworkNewtonStep, dense, stsp::ShootingPath::Dense)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NetworkNewtonStep, krylov, stsp::ShootingPath::MatrixFree)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)
    ->Unit(benchmark::kMillisecond);

// The 6 leading multipliers of the 1 s flow map at the same state by
// Arnoldi on its vector products (the Floquet step of the matrix-free path;
// not an orbit, so the trivial multiplier is absent).
void BM_NetworkLeadingMultipliers(benchmark::State& state) {
  const auto m = network(static_cast<int>(state.range(0)));
  const stsp::Vec x = after_transient(m);
  stsp::FloquetResult fl;
  for (auto _ : state) {
    fl = stsp::leading_floquet(m, x, 1.0, stsp::ShootingOptions::default_integrator(), {});
    benchmark::DoNotOptimize(fl.multipliers.data());
  }
  state.counters["n"] = static_cast<double>(state.range(0));
  state.counters["simulated_s"] = 1.0;
  state.counters["products"] = static_cast<double>(fl.products);
  state.counters["ritz_residual"] = fl.ritz_residual;
}
// Near a symmetric state the multipliers come in tight clusters of about N
// each; the Krylov-Schur restarts keep the wanted invariant subspace, and
// the product count (deterministic) depends on the clusters: 10, 25, 70,
// 106, 25 at N = 3, 10, 30, 100, 300, where the explicit restarts from one
// vector this replaced needed 10, 25, 196, 317, 25.
BENCHMARK(BM_NetworkLeadingMultipliers)
    ->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Arg(300)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
