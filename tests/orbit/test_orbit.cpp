// Periodic orbits: shooting, monodromy, Floquet multipliers, character and
// the attractor census, validated on systems with known answers first.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "cli_run.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"

using namespace stsp;

namespace {

std::unique_ptr<Model> preset_model(const std::string& name, bool static_synapses = false) {
  StspParameters p = select_presets(load_presets(), name).at(0).apply();
  p.static_synapses = static_synapses;
  return make_model("stsp", p);
}

OrbitOptions options(Method shooting = ShootingOptions::default_integrator().method,
                     int segments = 1, double rtol = 1e-10) {
  OrbitOptions o;
  o.shooting.integrator.method = shooting;
  o.shooting.integrator.rtol = rtol;
  o.shooting.integrator.atol = rtol * 1e-2;
  o.shooting.segments = segments;
  return o;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// The transient's first guess of m's cycle with the first three components
// moved by `offset`: a deliberately poor guess, so that shooting iterates.
std::pair<Vec, double> poor_guess(const Model& m, double offset) {
  const auto tr = detect_oscillation(m, m.default_initial_state(), TransientOptions{});
  EXPECT_EQ(tr.kind, TransientKind::Cycle) << tr.message;
  Vec guess = tr.x;
  guess.head(3).array() += offset;
  return {guess, tr.period};
}

// Central differences of the residual, one unknown at a time.
Mat fd_jacobian(ShootingProblem& p, const Vec& z, double h) {
  Mat J(p.size(), p.size());
  Vec rp(p.size()), rm(p.size());
  for (int j = 0; j < p.size(); ++j) {
    Vec zp = z, zm = z;
    const double dz = h * (1.0 + std::abs(z[j]));
    zp[j] += dz;
    zm[j] -= dz;
    p.evaluate(zp, rp);
    p.evaluate(zm, rm);
    J.col(j) = (rp - rm) / (2 * dz);
  }
  return J;
}

}  // namespace

TEST(Orbit, StuartLandauPeriodAndMultiplier) {
  const double lambda = 0.1, omega = 1.7;
  StuartLandau m(lambda, omega);
  const double T = 2 * std::numbers::pi / omega;
  for (Method meth : {Method::Dopri5, Method::Bdf}) {
    for (int seg : {1, 3}) {
      SCOPED_TRACE(method_name(meth) + " segments " + std::to_string(seg));
      const auto a = find_attractor(m, m.default_initial_state(), options(meth, seg, 1e-12));
      ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
      EXPECT_LT(rel(a.orbit.period, T), 1e-9);
      const auto& f = a.floquet;
      ASSERT_EQ(f.multipliers.size(), 2);
      EXPECT_LT(rel(f.modulus[f.leading], std::exp(-2 * lambda * T)), 1e-9);
      EXPECT_EQ(f.leading_kind, "real positive");
      EXPECT_LT(f.trivial_distance, 1e-9);
      EXPECT_GT(f.trivial_alignment, 1 - 1e-9);
      EXPECT_EQ(f.stability, Stability::Stable);
      EXPECT_NEAR(a.orbit.x0().norm(), std::sqrt(lambda), 1e-9);
    }
  }
}

TEST(Orbit, VanDerPolPeriod) {
  VanDerPol m(1.0);
  for (Method meth : {Method::Dopri5, Method::Bdf}) {
    SCOPED_TRACE(method_name(meth));
    const auto a = find_attractor(m, m.default_initial_state(), options(meth, 1, 1e-12));
    ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
    EXPECT_LT(rel(a.orbit.period, 6.663286859323130), 1e-9);
    EXPECT_LT(a.floquet.trivial_distance, 1e-8);
    EXPECT_EQ(a.floquet.stability, Stability::Stable);
    // Liouville: the product of the multipliers is exp(∫ div f dt) = exp(∫ μ(1 - x²) dt).
    double integral = 0;
    const auto& s = a.character.samples;
    for (std::size_t k = 0; k + 1 < s.t.size(); ++k) {
      const double x0 = s.x(0, k), x1 = s.x(0, k + 1);
      integral += 0.5 * ((1 - x0 * x0) + (1 - x1 * x1)) * (s.t[k + 1] - s.t[k]);
    }
    EXPECT_NEAR(std::log(std::abs(a.floquet.multipliers.prod())), integral, 1e-4);
  }
}

TEST(Orbit, TrivialMultiplierOfEveryPreset) {
  for (const auto& pr : load_presets()) {
    SCOPED_TRACE(pr.name);
    const auto m = preset_model(pr.name);
    const auto a = find_attractor(*m, m->default_initial_state(), options());
    ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
    EXPECT_LT(a.floquet.trivial_distance, 1e-6);
    EXPECT_GT(a.floquet.trivial_alignment, 0.999);
    EXPECT_LT(a.orbit.residual_norm, a.orbit.tolerance_used);
  }
}

TEST(Orbit, SingleAndMultipleShootingAgree) {
  const auto m = preset_model("C1");
  const auto [guess, period] = poor_guess(*m, 0.05);
  std::vector<ShootingResult> res;
  for (int seg : {1, 2, 5}) {
    ShootingOptions so;
    so.segments = seg;
    res.push_back(shoot(*m, guess, period * 1.001, so));
    ASSERT_TRUE(res.back().converged) << res.back().message;
    EXPECT_GE(res.back().iterations, 1);
  }
  for (std::size_t k = 1; k < res.size(); ++k) {
    EXPECT_LT(rel(res[k].period, res[0].period), 1e-9);
    EXPECT_LT((res[k].x0() - res[0].x0()).lpNorm<Eigen::Infinity>(), 1e-7);
    const auto f0 = floquet_analysis(*m, res[0].x0(), res[0].period, res[0].monodromy);
    const auto fk = floquet_analysis(*m, res[k].x0(), res[k].period, res[k].monodromy);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(fk.modulus[i], f0.modulus[i], 1e-7);
  }
}

TEST(Orbit, ShootingJacobianMatchesFiniteDifferences) {
  const auto m = preset_model("S2");
  const auto tr = detect_oscillation(*m, m->default_initial_state(), TransientOptions{});
  ASSERT_EQ(tr.kind, TransientKind::Cycle) << tr.message;
  for (Method meth : {Method::Rkf78, Method::Dopri5, Method::Bdf}) {
    SCOPED_TRACE(method_name(meth));
    IntegratorOptions io = ShootingOptions::default_integrator();
    io.method = meth;
    io.rtol = 1e-12;
    io.atol = 1e-14;
    ShootingProblem p(*m, 2, io, "z0");
    Vec f(m->dim());
    m->rhs(0, tr.x, f);
    p.set_phase_anchor(tr.x, f);
    Mat states(m->dim(), 2);
    states.col(0) = tr.x;
    VariationalFlow flow(*m, VariationalFlowOptions(io));
    flow.reset(0.0, tr.x, Mat());
    flow.advance(tr.period / 2);
    states.col(1) = flow.state();
    Vec z = p.pack(states, tr.period);
    z.head(m->dim()).array() += 0.01;  // off the orbit: a generic point
    Vec r(p.size()), drdp;
    Mat J;
    p.evaluate(z, r, &J, &drdp);
    const Mat Jfd = fd_jacobian(p, z, 1e-5);
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff(), 1e-6);
    // d r / d z0 against a central difference in the parameter.
    auto mp = m->clone(), mm = m->clone();
    const double dz0 = 1e-3;
    mp->set_parameter("z0", m->parameter("z0") + dz0);
    mm->set_parameter("z0", m->parameter("z0") - dz0);
    ShootingProblem pp(*mp, 2, io), pm(*mm, 2, io);
    pp.set_phase_anchor(tr.x, f);
    pm.set_phase_anchor(tr.x, f);
    Vec rp(p.size()), rm(p.size());
    pp.evaluate(z, rp);
    pm.evaluate(z, rm);
    const Vec fd = (rp - rm) / (2 * dz0);
    EXPECT_LT((drdp - fd).cwiseAbs().maxCoeff() / drdp.cwiseAbs().maxCoeff(), 1e-5);
  }
}

// Shooting's three carriers from the same poor guess (so that each
// iterates): RKF78 (the default), Dopri5 and CVODES sensitivities find the
// same orbit and the same multipliers.
TEST(Orbit, EveryShootingIntegratorFindsTheSameOrbit) {
  const auto m = preset_model("C1");
  const auto [guess, period] = poor_guess(*m, 0.01);
  std::vector<std::pair<ShootingResult, FloquetResult>> res;
  for (Method meth : {Method::Rkf78, Method::Dopri5, Method::Bdf}) {
    SCOPED_TRACE(method_name(meth));
    ShootingOptions so;
    so.integrator.method = meth;
    const ShootingResult s = shoot(*m, guess, period, so);
    ASSERT_TRUE(s.converged) << s.message;
    EXPECT_GE(s.iterations, 1);
    const FloquetResult fl = floquet_analysis(*m, s.x0(), s.period, s.monodromy_factors);
    EXPECT_LT(fl.trivial_distance, 1e-8);
    res.emplace_back(s, fl);
  }
  for (std::size_t k = 1; k < res.size(); ++k) {
    EXPECT_LT(rel(res[k].first.period, res[0].first.period), 1e-10) << k;
    EXPECT_LT((res[k].first.x0() - res[0].first.x0()).lpNorm<Eigen::Infinity>(), 1e-8) << k;
    for (int i = 0; i < m->dim(); ++i) {
      if (res[0].second.modulus[i] > 1e-7) {
        EXPECT_LT(rel(res[k].second.modulus[i], res[0].second.modulus[i]), 1e-7) << k << " mu" << i;
      }
    }
  }
}

// The settling run at its loose tolerance changes the first guess by less
// than shooting's tolerance: the same section, the same return time, and a
// state within the returns' own distance of the guess at full tolerance.
// The settling run and the section's window at the loose settle tolerance:
// the window's coarser samples move the section's level a little, so the
// section point moves along the orbit, but the guess is as good: the same
// period, and shooting needs no more Newton steps from it than from the
// guess of a transient run at the tight tolerance throughout.
TEST(Orbit, LooseSettlingGivesAsGoodAFirstGuess) {
  for (const char* name : {"C1", "S1", "S2", "T1"}) {
    SCOPED_TRACE(name);
    const auto m = preset_model(name);
    TransientOptions tight;
    tight.settle_rtol = tight.integrator.rtol;
    const auto a = detect_oscillation(*m, m->default_initial_state(), TransientOptions{});
    const auto b = detect_oscillation(*m, m->default_initial_state(), tight);
    ASSERT_EQ(a.kind, TransientKind::Cycle) << a.message;
    ASSERT_EQ(b.kind, TransientKind::Cycle) << b.message;
    EXPECT_EQ(a.section_component, b.section_component);
    EXPECT_LT(std::abs(a.section_level - b.section_level), 1e-2 * (1 + std::abs(b.section_level)));
    EXPECT_LT(rel(a.period, b.period), 1e-9);
    EXPECT_LT(10 * a.steps, 7 * b.steps);
    const ShootingOptions so;
    const auto from_a = shoot(*m, a.x, a.period, so);
    const auto from_b = shoot(*m, b.x, b.period, so);
    ASSERT_TRUE(from_a.converged) << from_a.message;
    ASSERT_TRUE(from_b.converged) << from_b.message;
    EXPECT_LE(from_a.iterations, from_b.iterations);
    EXPECT_LT(rel(from_a.period, from_b.period), 1e-9);
  }
  TransientOptions bad;
  bad.settle_rtol = 0;
  EXPECT_THROW(bad.validate(), InputError);
}

TEST(Orbit, CvodesAndVariationalMonodromyAgree) {
  const auto m = preset_model("T1");
  const auto a = find_attractor(*m, m->default_initial_state(), options(Method::Dopri5));
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  IntegratorOptions io = ShootingOptions::default_integrator();
  io.method = Method::Bdf;
  VariationalFlow flow(*m, VariationalFlowOptions(io, ErrorControl::StateAndTangents));
  flow.reset(0.0, a.orbit.x0(), Mat::Identity(m->dim(), m->dim()));
  flow.advance(a.orbit.period);
  const Mat M = flow.tangents();
  EXPECT_LT((M - a.orbit.monodromy).cwiseAbs().maxCoeff(), 1e-6 * M.cwiseAbs().maxCoeff());
}

// A product with a known spectrum spread over 45 (90) orders of e: a complex
// pair, a negative real multiplier and two (four) below the round-off of the
// largest, split into 20 factors F_k = V_k D_k V_{k-1}^{-1} with V_20 = V_0.
// Five dimensions take the dynamic-size path, nine the fixed-size one of the
// three-neuron network.
TEST(Floquet, PeriodicQrResolvesMultipliersBelowRoundOff) {
  for (const int n : {5, 9}) {
    SCOPED_TRACE(n);
    const int K = 20;
    Random rng(3);
    std::vector<Mat> V(K + 1);
    for (int k = 0; k < K; ++k) {
      V[k] = Mat::Identity(n, n);
      for (auto& v : V[k].reshaped()) v += rng.uniform(-0.3, 0.3);
    }
    V[K] = V[0];
    const double theta = 0.7;
    // ln|mu| of the real multipliers after the pair (the first is negative),
    // and the whole spectrum's, sorted, with the arguments.
    const std::vector<double> real_logs =
        n == 5 ? std::vector<double>{-20.0, -45.0}
               : std::vector<double>{-20.0, -45.0, -3.0, -7.0, -60.0, -90.0};
    std::vector<std::pair<double, double>> expected = {{0.0, 0.0}, {-1.0, theta}, {-1.0, -theta}};
    for (std::size_t i = 0; i < real_logs.size(); ++i)
      expected.emplace_back(real_logs[i], i == 0 ? std::numbers::pi : 0.0);
    std::stable_sort(expected.begin(), expected.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<Mat> F;
    for (int k = 1; k <= K; ++k) {
      Mat D = Mat::Zero(n, n);
      D(0, 0) = 1.0;
      const double r = std::exp(-1.0 / K), c = std::cos(theta / K), s = std::sin(theta / K);
      D.block(1, 1, 2, 2) << r * c, -r * s, r * s, r * c;
      for (std::size_t i = 0; i < real_logs.size(); ++i)
        D(3 + static_cast<int>(i), 3 + static_cast<int>(i)) =
            std::exp(real_logs[i] / K) * (i == 0 && k == 7 ? -1.0 : 1.0);
      F.push_back(V[k] * D * V[k - 1].inverse());
    }
    const PeriodicEigenvalues pe = periodic_eigenvalues(F);
    ASSERT_TRUE(pe.converged) << "max block " << pe.max_block;
    EXPECT_EQ(pe.max_block, 2);
    EXPECT_LT(pe.residual, 1e-10);
    for (int k = 0; k < n; ++k) {
      const auto [log_modulus, argument] = expected[static_cast<std::size_t>(k)];
      EXPECT_NEAR(pe.log_modulus[k], log_modulus, 1e-9) << k;
      if (argument == std::numbers::pi) EXPECT_NEAR(std::abs(pe.argument[k]), argument, 1e-9) << k;
      else EXPECT_NEAR(pe.argument[k], argument, 1e-9) << k;
    }
    // The formed product cannot resolve e^-45: its smallest eigenvalue is
    // round-off, which is what the periodic QR is for.
    const Eigen::VectorXcd direct =
        Eigen::EigenSolver<Mat>(monodromy_from_segments(F)).eigenvalues();
    EXPECT_GT(std::abs(std::log(direct.cwiseAbs().minCoeff()) + 45.0), 1.0);
  }
  EXPECT_THROW(periodic_eigenvalues({}), InputError);
}

TEST(Floquet, PeriodicQrOfKnownDiagonalAndRotationProducts) {
  // Diagonal pieces: exponents are the diagonal rates, whatever their spread.
  const double T = 5.0;
  std::vector<Mat> segs;
  for (int i = 0; i < 10; ++i) {
    Mat A = Mat::Zero(3, 3);
    A.diagonal() << std::exp(0.1 * T / 10), std::exp(-1.0 * T / 10), std::exp(-40.0 * T / 10);
    segs.push_back(A);
  }
  Vec rho = periodic_eigenvalues(segs).log_modulus / T;
  EXPECT_NEAR(rho[0], 0.1, 1e-12);
  EXPECT_NEAR(rho[1], -1.0, 1e-12);
  EXPECT_NEAR(rho[2], -40.0, 1e-10);
  // A complex pair: rotation by 0.3 rad times e^{-2 h} in the plane.
  Mat B(2, 2);
  B << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
  B *= std::exp(-2.0 * 0.5);
  rho = periodic_eigenvalues({B, B}).log_modulus / 1.0;
  EXPECT_NEAR(rho[0], -2.0, 1e-12);
  EXPECT_NEAR(rho[1], -2.0, 1e-12);
}


// Stuart-Landau with a strong radial contraction: the nontrivial multiplier
// exp(-2 lambda T) = e^{-100.5} is far below the round-off of the monodromy,
// and the factored Floquet analysis still gives the exponent -2 lambda.
TEST(Floquet, StuartLandauStrongContractionExactExponent) {
  const double lambda = 8.0, omega = 1.0;
  StuartLandau m(lambda, omega);
  Vec start(2);
  start << 0.5, 0.1;
  const auto a = find_attractor(m, start, options(Method::Dopri5, 1, 1e-12));
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  EXPECT_EQ(a.floquet.method, "periodic QR");
  EXPECT_LT(rel(a.orbit.period, 2 * std::numbers::pi / omega), 1e-9);
  EXPECT_LT(std::abs(a.floquet.exponents[0]), 1e-9);
  EXPECT_LT(rel(a.floquet.exponents[1], -2 * lambda), 1e-7);
  EXPECT_LT(a.floquet.method_agreement, 1e-9);  // the trivial one, the only one above 1e-6
}

// C1's weak exponents: the periodic QR over the Dopri5 factors of the shooting
// Jacobian against the periodic QR over 64 segment Jacobians from CVODES
// BDF: two integrators, two factorisations of the monodromy.
TEST(Floquet, C1WeakExponentsAgreeWithCvodesSegments) {
  const auto m = preset_model("C1");
  const auto a = find_attractor(*m, m->default_initial_state(), options(Method::Dopri5));
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  ASSERT_TRUE(a.floquet.periodic.converged);
  IntegratorOptions io = ShootingOptions::default_integrator();
  io.method = Method::Bdf;
  VariationalFlow flow(*m, VariationalFlowOptions(io, ErrorControl::StateAndTangents));
  const int segs = 64;
  std::vector<Mat> A(segs);
  Vec x = a.orbit.x0();
  for (int k = 0; k < segs; ++k) {
    flow.reset(0.0, x, Mat::Identity(m->dim(), m->dim()));
    flow.advance(a.orbit.period / segs);
    A[k] = flow.tangents();
    x = flow.state();
  }
  const PeriodicEigenvalues pe = periodic_eigenvalues(A);
  std::vector<double> ref(pe.log_modulus.data(), pe.log_modulus.data() + pe.log_modulus.size());
  for (double& r : ref) r /= a.orbit.period;
  // The weakest exponents are far below the round-off of the monodromy.
  EXPECT_LT(ref.back() * a.orbit.period, -100.0);
  for (int k = 0; k < m->dim(); ++k)
    EXPECT_NEAR(a.floquet.exponents[k], ref[k], 1e-5 * (1 + std::abs(ref[k]))) << k;
  EXPECT_LT(a.floquet.trivial_distance, 1e-6);
  EXPECT_LT(a.floquet.method_agreement, 1e-6);
}

// Shooting from a guess near twice the period converges to two traversals;
// the character sees it, so find_attractor can never report such an orbit.
TEST(Orbit, DoubleTraversalIsRecognised) {
  StuartLandau m(1.0, 1.0);
  const Vec x0 = (Vec(2) << 1.0, 0.0).finished();
  ShootingOptions so;
  const auto twice = shoot(m, x0, 2.02 * 2 * std::numbers::pi, so);
  ASSERT_TRUE(twice.converged) << twice.message;
  EXPECT_LT(rel(twice.period, 4 * std::numbers::pi), 1e-9);
  const IntegratorOptions io = sampling_integrator(ShootingOptions::default_integrator());
  EXPECT_EQ(characterise_orbit(m, twice.x0(), twice.period, io).traversals, 2);
  EXPECT_EQ(characterise_orbit(m, twice.x0(), twice.period / 2, io).traversals, 1);
  const auto c1 = preset_model("C1");
  const auto a = find_attractor(*c1, c1->default_initial_state(), options());
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  EXPECT_EQ(a.character.traversals, 1);  // a rotating wave: x(T/3) is a permutation, not x(0)
  EXPECT_EQ(characterise_orbit(*c1, a.orbit.x0(), 3 * a.orbit.period, io).traversals, 3);
}

TEST(Orbit, ParameterTangentMatchesNeighbouringOrbit) {
  const auto m = preset_model("C1");
  ShootingOptions so;
  so.parameter = "z0";
  const auto tr = detect_oscillation(*m, m->default_initial_state(), TransientOptions{});
  const auto base = shoot(*m, tr.x, tr.period, so);
  ASSERT_TRUE(base.converged) << base.message;
  auto m2 = m->clone();
  const double dp = 0.5;
  m2->set_parameter("z0", m->parameter("z0") + dp);
  ShootingOptions s2;
  const auto next =
      shoot(*m2, base.states, base.period, base.anchor_point, base.anchor_normal, s2);
  ASSERT_TRUE(next.converged) << next.message;
  EXPECT_NEAR((next.period - base.period) / dp, base.dperiod_dparam,
              1e-3 * std::abs(base.dperiod_dparam) + 1e-9);
}

TEST(Orbit, C1IsARotatingWave) {
  const auto m = preset_model("C1");
  const auto a = find_attractor(*m, m->default_initial_state(), options());
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  EXPECT_TRUE(a.character.rotating_wave);
  EXPECT_EQ(a.character.symmetry, "rotating wave Z3");
  EXPECT_LT(a.character.rotating_wave_deviation, 1e-6);
  ASSERT_EQ(a.character.peak_order.size(), 3u);
  EXPECT_EQ(a.character.peak_order[0], 0);
  // Rotating wave: equal means and amplitudes, peaks a third of a period apart.
  EXPECT_NEAR(a.character.mean[1], a.character.mean[0], 1e-6 * std::abs(a.character.mean[0]));
  EXPECT_NEAR(a.character.amplitude[2], a.character.amplitude[0], 1e-6 * a.character.amplitude[0]);
  for (int i = 1; i < 3; ++i) {
    double d = a.character.peak_phase[a.character.peak_order[i]] - a.character.peak_phase[0];
    d -= std::floor(d);
    EXPECT_NEAR(d, i / 3.0, 1e-3);
  }
}

TEST(Orbit, C1OneWinnerStartsReachAStableEquilibrium) {
  // The second attractor at C1 (README Findings): neuron 1 wins, 2 and 3 stay
  // equal, and the oscillation about it decays slowly (a stable focus).
  const auto m = preset_model("C1");
  Vec x0(9);
  x0 << 2.0, 1.33, 0.67, 1, 1, 1, 1, 1, 1;
  const auto a = find_attractor(*m, x0, options());
  ASSERT_EQ(a.kind, AttractorKind::Equilibrium) << a.message;
  const auto& e = a.equilibrium;
  EXPECT_EQ(e.spectrum.stability, Stability::Stable);
  EXPECT_EQ(e.symmetry.fixed_by, "(2 3)");
  EXPECT_GT(e.x[0], 0);
  EXPECT_LT(e.x[1], 0);
  EXPECT_LT(e.spectrum.eigenvalues[0].real(), 0);
  EXPECT_GT(std::abs(e.spectrum.eigenvalues[0].imag()), 1.0);  // a focus: the decaying oscillation
  const auto b = find_attractor(*m, m->default_initial_state(), options());
  EXPECT_FALSE(same_attractor(*m, a, b));
  EXPECT_TRUE(same_attractor(*m, a, a));
}

TEST(Orbit, StaticSynapsesGiveOnlyEquilibria) {
  const auto m = preset_model("C1", true);
  // Generic starts: stable equilibria, no cycle.
  for (const auto& start : random_initial_states(*m, 4, 1)) {
    const auto a = find_attractor(*m, start, options());
    ASSERT_EQ(a.kind, AttractorKind::Equilibrium) << a.message;
    EXPECT_EQ(a.equilibrium.spectrum.stability, Stability::Stable);
    Vec f(m->dim());
    m->rhs(0, a.equilibrium.x, f);
    EXPECT_LT(f.lpNorm<Eigen::Infinity>(), 1e-8);
  }
  // The default start has equal potentials, which static synapses keep equal:
  // it can only reach the synchronous equilibrium, a saddle.
  const auto d = find_attractor(*m, m->default_initial_state(), options());
  ASSERT_EQ(d.kind, AttractorKind::Equilibrium) << d.message;
  EXPECT_EQ(d.equilibrium.symmetry.fixed_by, "synchronous S3");
  EXPECT_EQ(d.equilibrium.spectrum.stability, Stability::Unstable);
}

TEST(Orbit, FailuresAreExplicit) {
  // Chaos: no periodic return.
  Lorenz lorenz;
  OrbitOptions o = options();
  o.transient.t_max = 60;
  const auto a = find_attractor(lorenz, lorenz.default_initial_state(), o);
  EXPECT_EQ(a.kind, AttractorKind::Unresolved);
  EXPECT_NE(a.message.find("no periodic return"), std::string::npos) << a.message;
  // Too few iterations from a poor guess: not converged, with the residual.
  VanDerPol vdp(1.0);
  ShootingOptions so;
  so.max_iterations = 1;
  Vec guess(2);
  guess << 1.5, 0.5;
  const auto s = shoot(vdp, guess, 7.5, so);
  EXPECT_FALSE(s.converged);
  EXPECT_GT(s.residual_norm, s.tolerance_used);
  EXPECT_NE(s.message.find("residual"), std::string::npos) << s.message;
  // A guess at an equilibrium has no phase condition.
  EXPECT_THROW(shoot(vdp, Vec::Zero(2), 6.0, so), NumericalError);
  // Bad options are input errors.
  so.segments = 0;
  EXPECT_THROW(shoot(vdp, guess, 6.0, so), InputError);
  IntegratorOptions ro;
  ro.method = Method::Rosenbrock4;
  EXPECT_THROW(VariationalFlow(vdp, VariationalFlowOptions(ro)), InputError);
}

namespace {

// Test systems without named parameters.
template <class Derived>
class NoParameters : public Model {
 public:
  std::vector<std::string> parameter_names() const override { return {}; }
  double parameter(const std::string& n) const override { throw InputError("no parameter " + n); }
  void set_parameter(const std::string& n, double) override {
    throw InputError("no parameter " + n);
  }
  void parameter_derivative(const std::string& n, double, ConstVecRef, VecRef) const override {
    throw InputError("no parameter " + n);
  }
  std::unique_ptr<Model> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

// A cycle whose largest component crosses the middle of its range upwards
// twice per period, so the first return to the section is not the period.
// (u, v) is a Stuart–Landau-like oscillator with the cycle r = 1 and
// T = 2π/ω exactly; w relaxes at rate k towards g = u + a (u² - v²), which on
// the cycle is cos θ + a cos 2θ: for a = 3 a high and a low maximum per turn,
// both above the mid-range level. The system is a skew product, so the
// multipliers are 1, exp(-2λT) (radial) and exp(-kT) (w), known exactly.
class TwoCrossingCycle final : public NoParameters<TwoCrossingCycle> {
 public:
  static constexpr double lambda = 0.1, omega = 2.0, k = 4.0, a = 3.0;
  std::string name() const override { return "two-crossing-cycle"; }
  int dim() const override { return 3; }
  std::vector<std::string> state_names() const override { return {"u", "v", "w"}; }
  Vec default_initial_state() const override { return Vec::Unit(3, 0) * 0.5; }
  void rhs(double, ConstVecRef x, VecRef f) const override {
    const double u = x[0], v = x[1], s = lambda * (1 - u * u - v * v);
    f[0] = s * u - omega * v;
    f[1] = omega * u + s * v;
    f[2] = k * (u + a * (u * u - v * v) - x[2]);
  }
  void jacobian(double, ConstVecRef x, MatRef J) const override {
    const double u = x[0], v = x[1], s = lambda * (1 - u * u - v * v);
    J << s - 2 * lambda * u * u, -2 * lambda * u * v - omega, 0,  //
        omega - 2 * lambda * u * v, s - 2 * lambda * v * v, 0,    //
        k * (1 + 2 * a * u), -2 * a * k * v, -k;
  }
};

// x' = 1 + x²: x = tan(t + atan x0) leaves every bound at t = π/2 - atan x0.
class FiniteTimeBlowUp final : public NoParameters<FiniteTimeBlowUp> {
 public:
  std::string name() const override { return "blow-up"; }
  int dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  Vec default_initial_state() const override { return Vec::Zero(1); }
  void rhs(double, ConstVecRef x, VecRef f) const override { f[0] = 1 + x[0] * x[0]; }
  void jacobian(double, ConstVecRef x, MatRef J) const override { J(0, 0) = 2 * x[0]; }
};

}  // namespace

TEST(Orbit, PeriodTwoReturnsGiveTheTruePeriod) {
  TwoCrossingCycle m;
  const double T = 2 * std::numbers::pi / TwoCrossingCycle::omega;
  const Vec start = m.default_initial_state();
  for (const Vec& x : {start, Vec(Vec::Ones(3))}) {
    Mat J(3, 3);
    m.jacobian(0, x, J);
    EXPECT_LT((J - finite_difference_jacobian(m, 0, x)).cwiseAbs().maxCoeff(), 1e-7);
  }
  const auto tr = detect_oscillation(m, start, TransientOptions{});
  ASSERT_EQ(tr.kind, TransientKind::Cycle) << tr.message;
  EXPECT_EQ(tr.section_component, 2);  // w has the largest range (~5 against 2)
  EXPECT_EQ(tr.returns, 2);
  EXPECT_LT(rel(tr.period, T), 1e-6) << tr.period;
  EXPECT_NEAR(tr.x[2], tr.section_level, 1e-6);
  EXPECT_LE(tr.return_distance, TransientOptions{}.return_tolerance);
  EXPECT_NEAR(tr.x.head(2).norm(), 1.0, 1e-5);  // on the cycle

  // Looking only for period-1 returns, the cycle is never matched: no
  // cycle with the first-return time as its period.
  TransientOptions one;
  one.max_multiplicity = 1;
  one.t_max = 60;
  const auto tr1 = detect_oscillation(m, start, one);
  EXPECT_EQ(tr1.kind, TransientKind::Unresolved) << tr1.message;
  EXPECT_NE(tr1.message.find("no periodic return"), std::string::npos) << tr1.message;

  // Shooting from the period-2 guess converges on the true period with the
  // exact multipliers.
  for (int seg : {1, 3}) {
    SCOPED_TRACE("segments " + std::to_string(seg));
    ShootingOptions so;
    so.segments = seg;
    so.integrator.rtol = 1e-12;
    so.integrator.atol = 1e-14;
    const auto s = shoot(m, tr.x, tr.period, so);
    ASSERT_TRUE(s.converged) << s.message;
    EXPECT_LT(rel(s.period, T), 1e-9);
    const auto f = floquet_analysis(m, s.x0(), s.period, s.monodromy);
    ASSERT_EQ(f.multipliers.size(), 3);
    EXPECT_EQ(f.trivial, 0);
    EXPECT_LT(f.trivial_distance, 1e-9);
    EXPECT_LT(rel(f.modulus[1], std::exp(-2 * TwoCrossingCycle::lambda * T)), 1e-9);
    EXPECT_NEAR(f.modulus[2], std::exp(-TwoCrossingCycle::k * T), 1e-10);
    EXPECT_EQ(f.stability, Stability::Stable);
  }
  // And the whole pipeline.
  const auto a = find_attractor(m, start, options());
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  EXPECT_EQ(a.transient.returns, 2);
  EXPECT_LT(rel(a.orbit.period, T), 1e-9);
}

TEST(Orbit, LorenzPeriodThreeReturns) {
  // At ρ = 160 Lorenz has a stable cycle that winds around both wings: the
  // transient's section is crossed more than once per period (three times
  // on y = its middle, four on z = its middle; which component's range the
  // chaotic transient's window makes the largest depends on the settling).
  Lorenz m(10.0, 160.0, 8.0 / 3.0);
  const auto a = find_attractor(m, m.default_initial_state(), options());
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  EXPECT_GT(a.transient.returns, 1);
  const double T = a.orbit.period;
  EXPECT_LT(rel(a.transient.period, T), 1e-6);
  EXPECT_LT(a.floquet.trivial_distance, 1e-8);
  EXPECT_EQ(a.floquet.stability, Stability::Stable);

  // Independently: CVODES Adams from the same start, on another section
  // (z = ρ - 1, the height of the equilibria C±, rising), and the smallest q
  // for which crossing j + q repeats crossing j.
  IntegratorOptions io;
  io.method = Method::Adams;
  io.rtol = 1e-12;
  io.atol = 1e-12;
  auto integ = make_integrator(m, io);
  integ->reset(0.0, m.default_initial_state());
  integ->advance(100.0);
  EventSpec ev;
  ev.count = 1;
  ev.direction = {+1};
  ev.g = [](double, ConstVecRef x, VecRef g) { g[0] = x[2] - 159.0; };
  integ->set_events(std::move(ev));
  integ->reset(integ->time(), Vec(integ->state()));
  std::vector<double> t;
  std::vector<Vec> x;
  while (t.size() < 20 && integ->time() < 200.0) {
    if (integ->advance(200.0).event) {
      t.push_back(integ->time());
      x.push_back(integ->state());
    }
  }
  ASSERT_EQ(t.size(), 20u);
  int q = 0;
  for (int p = 1; p <= 8 && q == 0; ++p)
    if ((x[10 + p] - x[10]).lpNorm<Eigen::Infinity>() < 1e-5 * (1 + x[10].lpNorm<Eigen::Infinity>()))
      q = p;
  ASSERT_GT(q, 1);  // four crossings of this section per period
  EXPECT_LT(rel(t[10 + q] - t[10], T), 1e-8) << t[10 + q] - t[10];
  EXPECT_GT(std::abs(t[11] - t[10] - T), 0.1 * T);  // the first return is not the period
}

TEST(Orbit, PeriodRunningAwayIsAFailure) {
  StuartLandau m(0.5, 1.0);
  const double T = 2 * std::numbers::pi;
  Vec x0(2);
  x0 << std::sqrt(0.5), 0.0;  // on the cycle
  ShootingOptions so;
  // A guess 1 % long and a band of 0.1 %: the solver finds the true period,
  // which lies outside the band, inside the range the cost function accepts.
  so.max_period_change = 1e-3;
  const auto s = shoot(m, x0, 1.01 * T, so);
  EXPECT_FALSE(s.converged);
  EXPECT_NE(s.message.find("period ran away"), std::string::npos) << s.message;
  EXPECT_LT(rel(s.period, T), 1e-8);  // the residual is small: only the guard says no
  EXPECT_EQ(s.monodromy.size(), 0);
  // The same guess with the default band converges.
  const auto ok = shoot(m, x0, 1.01 * T, ShootingOptions{});
  ASSERT_TRUE(ok.converged) << ok.message;
  EXPECT_LT(rel(ok.period, T), 1e-9);
  // A guess so short that no multiple of the period lies in the range the
  // cost function accepts: the solver cannot converge, and says so.
  so.max_period_change = 0.1;
  const auto far = shoot(m, x0, 0.2 * T, so);
  EXPECT_FALSE(far.converged);
  EXPECT_NE(far.message, "converged");
  EXPECT_FALSE(far.message.empty());
  EXPECT_TRUE(far.message.find("no convergence") != std::string::npos ||
              far.message.find("shooting failed") != std::string::npos)
      << far.message;
  EXPECT_LT(far.period, 2 * 0.2 * T * 1.1);
}

TEST(Orbit, IntegratorFailuresAreReported) {
  // The transient run blows up at t = π/2: a failure with the integrator's reason.
  FiniteTimeBlowUp blow;
  const auto a = find_attractor(blow, blow.default_initial_state(), options());
  EXPECT_EQ(a.kind, AttractorKind::Failed);
  EXPECT_NE(a.message.find("transient run failed"), std::string::npos) << a.message;
  // CVODES allowed too few steps for one period: the shooting fails, not converged.
  VanDerPol vdp(1.0);
  ShootingOptions so;
  so.integrator.method = Method::Bdf;
  so.integrator.max_steps = 5;
  Vec guess(2);
  guess << 2.0, 0.0;
  const auto s = shoot(vdp, guess, 6.66, so);
  EXPECT_FALSE(s.converged);
  EXPECT_NE(s.message.find("shooting failed"), std::string::npos) << s.message;
  EXPECT_EQ(s.monodromy.size(), 0);
}

TEST(Orbit, RandomStartsAreReproducible) {
  const auto m = preset_model("C1");
  const auto a = random_initial_states(*m, 5, 42), b = random_initial_states(*m, 5, 42);
  const auto c = random_initial_states(*m, 5, 43);
  ASSERT_EQ(a.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a[k], b[k]);
    EXPECT_NE(a[k], c[k]);
    EXPECT_TRUE((a[k].segment(3, 3).array() == 1.0).all());  // U_max = 1: u stays 1
    EXPECT_TRUE((a[k].tail(3).array() >= 0).all() && (a[k].tail(3).array() <= 1).all());
  }
}

TEST(Orbit, CensusGroupsSymmetricCopies) {
  // Van der Pol has one cycle: every start lands on it.
  VanDerPol m(1.0);
  const auto classes = attractor_census(m, random_initial_states(m, 4, 7), options());
  ASSERT_EQ(classes.size(), 1u);
  EXPECT_EQ(classes[0].starts.size(), 4u);
  // At C1 the one-winner states of neuron 1 and of neuron 2 are one class.
  const auto net = preset_model("C1");
  Vec s1(9), s2(9);
  s1 << 2.0, 1.33, 0.67, 1, 1, 1, 1, 1, 1;
  s2 << 1.33, 2.0, 0.67, 1, 1, 1, 1, 1, 1;
  const auto c = attractor_census(*net, {s1, s2, net->default_initial_state()}, options());
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].representative.kind, AttractorKind::Equilibrium);
  EXPECT_EQ(c[1].representative.kind, AttractorKind::Cycle);
  EXPECT_EQ(c[0].starts, (std::vector<int>{0, 1}));
  EXPECT_EQ(c[1].starts, (std::vector<int>{2}));
}

// ---------------------------------------------------------------- stsp orbit

namespace {

using stsp_test::run_cli;

std::vector<CsvRow> csv_rows(const std::string& csv) { return CsvTable::parse(csv, "csv").rows(); }

}  // namespace

TEST(OrbitCli, EveryPresetHasAStableRotatingWave) {
  const auto r = run_cli("orbit --preset all --format csv");
  ASSERT_EQ(r.status, 0);
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& row : rows) {
    SCOPED_TRACE(row.text("set"));
    EXPECT_EQ(row.text("kind"), "cycle");
    EXPECT_EQ(row.text("stability"), "stable");
    EXPECT_EQ(row.text("symmetry"), "rotating wave Z3");
    EXPECT_LT(row.number("mu_trivial_err"), 1e-6);
  }
}

TEST(OrbitCli, BadInput) {
  EXPECT_EQ(run_cli("orbit --preset C1 --segments 0").status, 2);
  EXPECT_EQ(run_cli("orbit --preset C1 --integrator rosenbrock4").status, 2);
  EXPECT_EQ(run_cli("orbit --preset C1 --samples 100").status, 2);
}

TEST(OrbitCli, WritesTheSampledOrbit) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("stsp_orbit_" + std::to_string(::getpid()) + ".csv");
  const auto r = run_cli("orbit --model van-der-pol --samples 120 --orbit-file " + file.string());
  ASSERT_EQ(r.status, 0);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const auto rows = csv_rows(ss.str());
  std::filesystem::remove(file);
  ASSERT_EQ(rows.size(), 121u);
  EXPECT_NEAR(rows.back().number("t"), 6.663286859323130, 1e-8);
  EXPECT_NEAR(rows.back().number("x"), rows.front().number("x"), 1e-6);
}

TEST(OrbitCli, MultipleShootingAgreesWithSingleShooting) {
  // A coarse transient, so that the shooting has to iterate from its guess.
  std::vector<double> period;
  for (int seg : {1, 4}) {
    SCOPED_TRACE("segments " + std::to_string(seg));
    const auto r = run_cli("orbit --preset C1 --transient-rtol 1e-5 --tolerance 1e-12 --precision 15 "
                           "--format csv --segments " + std::to_string(seg));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto rows = csv_rows(r.out);
    ASSERT_EQ(rows.size(), 1u);
    const auto& row = rows[0];
    EXPECT_EQ(row.text("kind"), "cycle");
    EXPECT_EQ(row.text("segments"), std::to_string(seg));
    EXPECT_EQ(row.text("returns"), "1");
    EXPECT_GE(row.integer("iterations"), 1);
    EXPECT_LE(row.number("residual"), row.number("tolerance"));
    EXPECT_LT(row.number("mu_trivial_err"), 1e-6);
    period.push_back(row.number("period_s"));
  }
  EXPECT_LT(rel(period[1], period[0]), 1e-8);
}

TEST(OrbitCli, EveryFailureIsExplicit) {
  // No oscillation: Lorenz chaos within the time allowed.
  const auto chaos = run_cli("orbit --model lorenz --t-max 60");
  EXPECT_EQ(chaos.status, 3);
  EXPECT_NE(chaos.err.find("no periodic return"), std::string::npos) << chaos.err;
  EXPECT_TRUE(chaos.out.empty());
  // The period leaves the band about the transient's coarse guess.
  const std::string away = " --transient-rtol 1e-5 --max-period-change 1e-12";
  const auto ran = run_cli("orbit --preset C1" + away);
  EXPECT_EQ(ran.status, 3);
  EXPECT_NE(ran.err.find("period ran away"), std::string::npos) << ran.err;
  EXPECT_TRUE(ran.out.empty());
  // Non-convergence: one Ceres iteration from a coarse guess.
  const std::string one = " --transient-rtol 1e-4 --max-iterations 1";
  const auto nc = run_cli("orbit --preset C1" + one);
  EXPECT_EQ(nc.status, 3);
  EXPECT_NE(nc.err.find("no convergence: residual"), std::string::npos) << nc.err;
  // An integrator failure: CVODES or Dopri5 allowed five steps per period.
  // Ceres' own log line for the failed evaluation must not reach stderr.
  for (const char* integ : {"bdf", "dopri5"}) {
    const auto steps =
        run_cli(std::string("orbit --model van-der-pol --max-steps 5 --integrator ") + integ);
    EXPECT_EQ(steps.status, 3);
    EXPECT_NE(steps.err.find("shooting failed"), std::string::npos) << steps.err;
    EXPECT_EQ(std::count(steps.err.begin(), steps.err.end(), '\n'), 1) << steps.err;
  }
  for (const auto* r : {&chaos, &ran, &nc})
    EXPECT_EQ(std::count(r->err.begin(), r->err.end(), '\n'), 1) << r->err;
  EXPECT_EQ(run_cli("orbit --preset C1 --max-period-change 0").status, 2);

  // In a table of several sets each failed row says why, with its residual,
  // and carries no period or multipliers.
  for (const std::string& args : {away, one}) {
    SCOPED_TRACE(args);
    const auto r = run_cli("orbit --preset C1,T1 --format csv" + args);
    EXPECT_NE(r.err.find("2 of 2 rows failed"), std::string::npos) << r.err;
    const auto rows = csv_rows(r.out);
    ASSERT_EQ(rows.size(), 2u);
    for (const auto& row : rows) {
      SCOPED_TRACE(row.text("set"));
      EXPECT_EQ(row.text("kind"), "failed");
      const bool ran_away = args == away;
      EXPECT_EQ(row.text("status").find(ran_away ? "period ran away" : "no convergence"), 0u)
          << row.text("status");
      if (!ran_away) {
        EXPECT_GT(row.number("residual"), row.number("tolerance"));
      }
      EXPECT_TRUE(row.text("period_s").empty());
      EXPECT_TRUE(row.text("mu_trivial_err").empty());
      EXPECT_TRUE(row.text("stability").empty());
      EXPECT_FALSE(row.text("residual").empty());
    }
  }
}
