// Lyapunov spectra against known answers: Lorenz (published spectrum, exact
// sum), Stuart-Landau (exact), an equilibrium (Jacobian eigenvalues), and the
// C1 limit cycle of the STSP network against its Floquet exponents, computed
// here independently from segment monodromies of the periodic orbit.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "cli_run.hpp"
#include "lyapunov_paths.hpp"
#include "stsp/integrate/cvode_integrator.hpp"
#include "stsp/core/error.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"
#include "stsp/orbit/periodic_qr.hpp"

using namespace stsp;

namespace {

LyapunovOptions options(Method m, double duration, double rtol = 1e-8, double atol = 1e-10) {
  LyapunovOptions o;
  o.integrator.method = m;
  o.integrator.rtol = rtol;
  o.integrator.atol = atol;
  o.duration = duration;
  return o;
}

std::unique_ptr<Model> c1() {
  return make_model("stsp", select_presets(load_presets(), "C1").at(0).apply());
}

// A point on the C1 cycle and its period, from two successive upward
// crossings of x_1 = 0 after a long transient.
struct Cycle {
  Vec x0;
  double period = 0, closure = 0;
};

Cycle find_cycle(const Model& m) {
  IntegratorOptions io;
  io.rtol = 1e-12;
  io.atol = 1e-12;
  CvodeIntegrator in(m, io);
  EventSpec ev;
  ev.count = 1;
  ev.g = [](double, ConstVecRef x, VecRef g) { g[0] = x[0]; };
  ev.direction = {1};
  in.set_events(ev);
  in.reset(0, m.default_initial_state());
  in.advance(200);
  in.advance(1e9);
  Cycle c;
  const double t1 = in.time();
  c.x0 = in.state();
  in.advance(1e9);
  c.period = in.time() - t1;
  c.closure = (in.state() - c.x0).norm();
  return c;
}

// Floquet exponents from `segments` CVODES monodromy pieces of the cycle.
std::vector<double> floquet_reference(const Model& m, const Cycle& c, int segments) {
  IntegratorOptions io;
  io.rtol = 1e-12;
  io.atol = 1e-12;
  CvodeIntegrator in(m, io);
  const int n = m.dim();
  in.enable_sensitivities(n);
  std::vector<Mat> segs;
  Vec x = c.x0;
  for (int i = 0; i < segments; ++i) {
    in.reset(i * c.period / segments, x, Mat::Identity(n, n));
    in.advance((i + 1) * c.period / segments);
    segs.push_back(in.sensitivities());
    x = in.state();
  }
  const PeriodicEigenvalues pe = periodic_eigenvalues(segs);
  std::vector<double> rho(pe.log_modulus.data(), pe.log_modulus.data() + pe.log_modulus.size());
  for (double& r : rho) r /= c.period;
  return rho;
}

std::vector<double> sorted_desc(std::vector<double> v) {
  std::sort(v.rbegin(), v.rend());
  return v;
}

void expect_agree_within_errors(const LyapunovResult& a, const LyapunovResult& b,
                                const std::string& what) {
  ASSERT_EQ(a.exponents.size(), b.exponents.size());
  for (std::size_t i = 0; i < a.exponents.size(); ++i) {
    const double se = std::hypot(a.standard_errors[i], b.standard_errors[i]);
    EXPECT_LE(std::abs(a.exponents[i] - b.exponents[i]), 3 * se + 1e-6)
        << what << ": exponent " << i + 1 << " " << a.exponents[i] << " vs " << b.exponents[i]
        << " (combined s.e. " << se << ")";
  }
}

}  // namespace

TEST(Lyapunov, LorenzPublishedSpectrumAndExactSum) {
  Lorenz m;
  const auto r = lyapunov_spectrum(m, m.default_initial_state(), options(Method::Dopri5, 10000));
  ASSERT_EQ(r.exponents.size(), 3u);
  EXPECT_NEAR(r.exponents[0], 0.9056, 0.01);
  EXPECT_LT(r.standard_errors[0], 0.005);
  EXPECT_NEAR(r.exponents[1], 0.0, 0.01);
  EXPECT_EQ(r.nearest_zero, 1);
  EXPECT_NEAR(r.sum, -(10.0 + 1.0 + 8.0 / 3.0), 1e-6);
  // A constant's integral: exact but for the rounding of ~1e5 steps' sums.
  EXPECT_NEAR(r.mean_divergence, -(10.0 + 1.0 + 8.0 / 3.0), 1e-11);
  EXPECT_EQ(r.verdict, "chaos");
  EXPECT_NEAR(r.kaplan_yorke, 2.0 + r.exponents[0] / std::abs(r.exponents[2]), 1e-12);
}

TEST(Lyapunov, LorenzCvodeAgreesWithOdeint) {
  Lorenz m;
  const auto a = lyapunov_spectrum(m, m.default_initial_state(), options(Method::Adams, 1000));
  const auto b = lyapunov_spectrum(m, m.default_initial_state(), options(Method::Dopri5, 1000));
  expect_agree_within_errors(a, b, "Lorenz adams vs dopri5");
  EXPECT_NEAR(a.sum, -(10.0 + 1.0 + 8.0 / 3.0), 1e-6);
  EXPECT_NEAR(a.exponents[0], 0.9056, 3 * a.standard_errors[0] + 0.01);
}

TEST(Lyapunov, StuartLandauExact) {
  const double lambda = 0.7, omega = 2.0;
  StuartLandau m(lambda, omega);
  for (Method meth : {Method::Bdf, Method::Dopri5}) {
    auto o = options(meth, 100, 1e-10, 1e-12);
    o.transient = 20;
    const auto r = lyapunov_spectrum(m, m.default_initial_state(), o);
    EXPECT_NEAR(r.exponents[0], 0.0, 1e-6) << method_name(meth);
    EXPECT_NEAR(r.exponents[1], -2 * lambda, 1e-6) << method_name(meth);
    EXPECT_NEAR(r.sum, r.mean_divergence, 1e-6) << method_name(meth);
    EXPECT_EQ(r.verdict, "limit cycle") << method_name(meth);
    EXPECT_DOUBLE_EQ(r.kaplan_yorke, 1.0);
  }
}

TEST(Lyapunov, StableEquilibriumGivesJacobianEigenvalues) {
  // Lorenz at rho = 0.5: the origin attracts, with real eigenvalues.
  Lorenz m(10.0, 0.5, 8.0 / 3.0);
  auto o = options(Method::Dopri5, 50, 1e-10, 1e-14);
  o.transient = 0;
  const auto r = lyapunov_spectrum(m, m.default_initial_state(), o);
  const double d = std::sqrt(81.0 + 4 * 10.0 * 0.5);
  const std::vector<double> exact{(-11 + d) / 2, -8.0 / 3.0, (-11 - d) / 2};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.exponents[i], exact[i], 0.02) << i;
  EXPECT_EQ(r.verdict, "equilibrium");
  EXPECT_DOUBLE_EQ(r.kaplan_yorke, 0.0);
}

TEST(Lyapunov, C1MatchesFloquetExponentsWithEveryIntegrator) {
  const auto m = c1();
  const Cycle c = find_cycle(*m);
  ASSERT_GT(c.period, 1.0);
  ASSERT_LT(c.closure, 1e-5);
  const auto floq = floquet_reference(*m, c, 40);
  // The reference's own checks: the trivial exponent and Liouville's sum.
  EXPECT_NEAR(*std::min_element(floq.begin(), floq.end(),
                                [](double a, double b) { return std::abs(a) < std::abs(b); }),
              0.0, 1e-6);
  const auto coarse = floquet_reference(*m, c, 20);
  for (std::size_t i = 0; i < floq.size(); ++i) EXPECT_NEAR(floq[i], coarse[i], 1e-6) << i;

  auto od = options(Method::Dopri5, 1000);
  const auto a = lyapunov_spectrum(*m, m->default_initial_state(), od);
  // CVODE restarts its multistep method at every QR, which makes it slow:
  // average over whole periods, which removes the O(1/T) boundary term.
  auto cv = options(Method::Bdf, 20 * c.period);
  cv.blocks = 10;
  const auto b = lyapunov_spectrum(*m, m->default_initial_state(), cv);
  const auto rk = lyapunov_spectrum(*m, m->default_initial_state(), options(Method::Rkf78, 1000));
  for (const auto* r : {&a, &b, &rk}) {
    const auto lam = sorted_desc(r->exponents);
    ASSERT_EQ(lam.size(), 9u);
    const char* name = r == &a ? "dopri5" : r == &b ? "bdf" : "rkf78";
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(lam[i], floq[i], 0.02) << name << " exponent " << i + 1;
    EXPECT_NEAR(r->sum, r->mean_divergence, 1e-5);
    EXPECT_EQ(r->verdict, "limit cycle");
  }
  expect_agree_within_errors(a, b, "C1 dopri5 vs bdf");
  expect_agree_within_errors(rk, b, "C1 rkf78 vs bdf");
  EXPECT_LT(floq.back(), -20.0);  // the strongly contracting direction is in the test
}

// C1's 1000 s spectrum with the defaults (RKF78) is Dopri5's, strict and
// default, to 1e-4 in every exponent, for a fraction of the right-hand
// sides, and its Liouville residual stays below 1e-5.
TEST(Lyapunov, DefaultErrorControlKeepsC1SpectrumOfTheStrictPath) {
  stsp_test::expect_default_error_control_keeps_spectrum(*c1(), 1e-4, 1e-5);
}

// Dopri5's state+columns control (tangent entries measured against their
// column's size, at 100x the tolerances) keeps C1's 1000 s spectrum of
// Dopri5's default path to 1e-4 in every exponent (the degenerate ones as a
// set), for at most 70 % of its right-hand sides.
TEST(Lyapunov, TangentColumnControlKeepsC1SpectrumOfTheDefaultPath) {
  const auto m = c1();
  LyapunovOptions columns;
  columns.integrator.method = Method::Dopri5;
  const LyapunovOptions reference = columns;
  columns.error_control = ErrorControl::StateAndTangentColumns;
  const auto a = lyapunov_spectrum(*m, m->default_initial_state(), columns);
  stsp_test::expect_spectrum_of_path(*m, a, reference, 1e-4, 0.7);
  // Its own check, looser than the default's 1e-5 by the factor's trade.
  EXPECT_NEAR(a.sum, a.mean_divergence, 1e-4);
}

// After a QR the tangent vectors are orthonormal again, and the step the
// controller learned at the end of the interval fails them; the first step
// after a reset starts at the proposal after the previous interval's first
// step instead. C1, 200 s, rejected steps per interval: RKF78 0.43 (1.02
// without that rule), Dopri5 0.90 (1.80).
TEST(Lyapunov, StepsAfterAQrAreSeldomRejected) {
  const auto m = c1();
  for (const auto& [method, bound] : {std::pair{Method::Rkf78, 0.6}, {Method::Dopri5, 1.2}}) {
    auto o = options(method, 200);
    o.transient = 0;  // the rejections counted are the tangent flow's
    const auto r = lyapunov_spectrum(*m, m->default_initial_state(), o);
    EXPECT_LT(static_cast<double>(r.stats.error_test_failures),
              bound * static_cast<double>(r.intervals))
        << method_name(method) << ": " << r.stats.error_test_failures << " rejected steps, "
        << r.intervals << " intervals";
  }
}

// CVODES keeps its tangents as strictly controlled as the state by default.
TEST(Lyapunov, CvodesDefaultIsTheStrictPath) {
  Lorenz m;
  auto o = options(Method::Bdf, 20);
  o.transient = 5;
  auto strict = o;
  strict.tangent_tolerance = 1;
  const auto a = lyapunov_spectrum(m, m.default_initial_state(), o);
  const auto b = lyapunov_spectrum(m, m.default_initial_state(), strict);
  EXPECT_EQ(a.exponents, b.exponents);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
}

TEST(Lyapunov, SeededAndReproducible) {
  Lorenz m;
  auto o = options(Method::Dopri5, 200);
  o.transient = 10;
  const auto a = lyapunov_spectrum(m, m.default_initial_state(), o);
  const auto b = lyapunov_spectrum(m, m.default_initial_state(), o);
  EXPECT_EQ(a.exponents, b.exponents);
  EXPECT_EQ(a.standard_errors, b.standard_errors);
  o.seed = 7;
  const auto c = lyapunov_spectrum(m, m.default_initial_state(), o);
  EXPECT_NE(a.exponents, c.exponents);
  expect_agree_within_errors(a, c, "seed 1 vs seed 7");
  const Mat Q = random_orthonormal(5, 3, 42);
  EXPECT_LT((Q.transpose() * Q - Mat::Identity(3, 3)).norm(), 1e-14);
  EXPECT_EQ(Q, random_orthonormal(5, 3, 42));
}

TEST(Lyapunov, RunningEstimateAndLeadingSubset) {
  Lorenz m;
  auto o = options(Method::Dopri5, 100);
  o.transient = 10;
  o.exponents = 2;
  o.running_every = 10;
  const auto r = lyapunov_spectrum(m, m.default_initial_state(), o);
  ASSERT_EQ(r.exponents.size(), 2u);
  EXPECT_FALSE(r.full_spectrum);
  ASSERT_EQ(r.running.size(), 10u);
  EXPECT_NEAR(r.running.back().t, 100.0, 1e-9);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r.running.back().exponents[i], r.exponents[i], 1e-12);
  for (std::size_t j = 1; j < r.running.size(); ++j) EXPECT_GT(r.running[j].t, r.running[j - 1].t);
  // A partial spectrum still decides chaos: one exponent is positive.
  EXPECT_EQ(r.verdict, "chaos");
}

TEST(Lyapunov, DerivedNumbers) {
  EXPECT_NEAR(kaplan_yorke_dimension({0.9056, 0.0, -14.5723}), 2.0 + 0.9056 / 14.5723, 1e-12);
  EXPECT_DOUBLE_EQ(kaplan_yorke_dimension({0.0, -1.0}), 1.0);
  EXPECT_DOUBLE_EQ(kaplan_yorke_dimension({-0.5, -1.0}), 0.0);
  EXPECT_DOUBLE_EQ(kaplan_yorke_dimension({0.0, 0.0, -3.0}), 2.0);
  const std::vector<double> band(3, 0.01);
  EXPECT_EQ(classify_spectrum({0.5, 0.0, -3}, band, true, 3).verdict, "chaos");
  EXPECT_EQ(classify_spectrum({0.5, 0.2, -3}, band, true, 3).verdict, "hyperchaos");
  EXPECT_EQ(classify_spectrum({0.005, -1, -3}, band, true, 3).verdict, "limit cycle");
  EXPECT_EQ(classify_spectrum({0.005, -0.004, -3}, band, true, 3).verdict, "torus");
  EXPECT_EQ(classify_spectrum({-0.1, -1, -3}, band, true, 3).verdict, "equilibrium");
  EXPECT_EQ(classify_spectrum({0.0, 0.0}, {0.01, 0.01}, false, 3).verdict, "undetermined");
  const auto v = classify_spectrum({0.0, -0.05, -1}, {0.01, 0.1, 0.01}, true, 3);
  EXPECT_EQ(v.verdict, "torus");  // -0.05 lies within its 3 s.e. band
  EXPECT_NE(v.rule.find("3 standard errors"), std::string::npos);
}

TEST(Lyapunov, RejectsBadOptions) {
  Lorenz m;
  const Vec x0 = m.default_initial_state();
  auto bad = [&](auto change) {
    auto o = options(Method::Dopri5, 10);
    change(o);
    EXPECT_THROW(lyapunov_spectrum(m, x0, o), InputError);
  };
  bad([](LyapunovOptions& o) { o.exponents = 4; });
  bad([](LyapunovOptions& o) { o.exponents = -1; });
  bad([](LyapunovOptions& o) { o.duration = 0; });
  bad([](LyapunovOptions& o) { o.transient = -1; });
  bad([](LyapunovOptions& o) { o.blocks = 1; });
  bad([](LyapunovOptions& o) { o.interval = -0.1; });
  bad([](LyapunovOptions& o) { o.max_contraction = 1; });
  bad([](LyapunovOptions& o) { o.integrator.method = Method::Rosenbrock4; });
  bad([](LyapunovOptions& o) { o.integrator.rtol = -1; });
  Vec nan = x0;
  nan[1] = NAN;
  EXPECT_THROW(lyapunov_spectrum(m, nan, options(Method::Dopri5, 10)), InputError);
  EXPECT_THROW(periodic_eigenvalues({}), InputError);
}

using stsp_test::run_cli;

TEST(LyapunovCli, LorenzCsvWithRunningEstimate) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("stsp_lyap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto r = run_cli("lyapunov --model lorenz --transient 10 --duration 100 --format csv "
                         "--running " + (dir / "run.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto table = CsvTable::parse(r.out, "stdout");
  ASSERT_EQ(table.size(), 1u);
  const CsvRow& row = table[0];
  EXPECT_EQ(row.text("status"), "ok");
  EXPECT_EQ(row.text("verdict"), "chaos");
  EXPECT_NEAR(row.number("lambda1"), 0.9056, 0.1);
  EXPECT_NEAR(row.number("lambda_sum"), -(10.0 + 1.0 + 8.0 / 3.0), 1e-6);
  EXPECT_NE(r.err.find("verdict rule"), std::string::npos);
  const auto running = CsvTable::read(dir / "run.csv");
  EXPECT_EQ(running.size(), 100u);  // every duration / 100
  fs::remove_all(dir);
}

TEST(LyapunovCli, BadInputWritesNothing) {
  namespace fs = std::filesystem;
  const fs::path outp = fs::temp_directory_path() / ("stsp_lyap_bad_" + std::to_string(::getpid()));
  for (const std::string args :
       {"--model lorenz --exponents 4", "--model lorenz --blocks 1", "--preset C1 --duration -5",
        "--model lorenz --integrator rosenbrock4", "--preset nope", "--model lorenz --x0 1,2",
        "--model lorenz --error-control tangents", "--model lorenz --tangent-tolerance 0.5"}) {
    const auto r = run_cli("lyapunov " + args + " --output " + outp.string());
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(outp)) << args;
  }
}

// chaos-U4's cycle has two complex pairs of Floquet multipliers: --floquet
// gives each pair one exponent, ln|mu|/T, and every exponent is the one
// `stsp orbit --multipliers` prints, digit for digit.
TEST(LyapunovCli, FloquetColumnsAreTheOrbitMultipliers) {
  const auto lyap = run_cli("lyapunov --preset chaos-U4 --transient 0 --align 0 --duration 5 "
                            "--floquet --format csv");
  ASSERT_EQ(lyap.status, 0) << lyap.err;
  const auto orbit = run_cli("orbit --preset chaos-U4 --multipliers --format csv");
  ASSERT_EQ(orbit.status, 0) << orbit.err;
  const auto lt = CsvTable::parse(lyap.out, "lyapunov"), ot = CsvTable::parse(orbit.out, "orbit");
  const auto &l = lt[0], &o = ot[0];
  ASSERT_EQ(l.text("floquet_status"), "cycle");
  int pairs = 0;
  for (int k = 1; k <= 9; ++k) {
    const std::string i = std::to_string(k);
    EXPECT_EQ(l.text("floquet" + i), o.text("floquet" + i)) << "exponent " << k;
    if (k < 9 && o.number("mu" + i + "_arg") > 0) {
      ++pairs;
      const std::string j = std::to_string(k + 1);
      EXPECT_DOUBLE_EQ(o.number("mu" + j + "_arg"), -o.number("mu" + i + "_arg"));
      EXPECT_EQ(l.text("floquet" + i), l.text("floquet" + j)) << "pair " << k << ", " << k + 1;
    }
  }
  EXPECT_EQ(pairs, 2);
  EXPECT_NEAR(l.number("floquet3"), -1.83040, 1e-5);
}
