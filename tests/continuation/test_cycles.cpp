// Periodic-orbit continuation by collocation: the solver's parts on known
// answers, then the STSP rotating wave's branches, each special point
// checked against a second method (shooting).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "collocation.hpp"
#include "cycle_support.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/model/reference_models.hpp"

using namespace stsp;
using namespace stsp::test;

TEST(Collocation, GaussTableauIntegratesPolynomialsExactly) {
  for (int s = 1; s <= 7; ++s) {
    const auto& g = detail::GaussTableau::get(s);
    for (int m = 0; m < 2 * s; ++m) {
      double q = 0;
      for (int k = 0; k < s; ++k) q += g.b[k] * std::pow(g.c[k], m);
      EXPECT_NEAR(q, 1.0 / (m + 1), 1e-14) << "s = " << s << ", degree " << m;
    }
    // Stage order s: A c^m = c^(m+1) / (m+1) for m < s.
    for (int m = 0; m < s; ++m)
      for (int k = 0; k < s; ++k) {
        double a = 0;
        for (int l = 0; l < s; ++l) a += g.A(k, l) * std::pow(g.c[l], m);
        EXPECT_NEAR(a, std::pow(g.c[k], m + 1) / (m + 1), 1e-13) << "s = " << s;
      }
  }
}

TEST(Collocation, CyclicChainSolvesWithGrowthFarBeyondRoundOff) {
  // 60 blocks that each stretch one direction by e^3 (a product of 1e78,
  // as on an unstable orbit) and contract another: the orthogonal
  // elimination must still solve the bordered cyclic system to round-off.
  const int d = 4, N = 60, nz = 2;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Mat M(r, c);
    for (Eigen::Index k = 0; k < M.size(); ++k) M.data()[k] = g(rng);
    return M;
  };
  std::vector<Mat> P, U, C;
  for (int j = 0; j < N; ++j) {
    const Mat Q = rnd(d, d).householderQr().householderQ();
    Vec s = Vec::Ones(d);
    s[0] = std::exp(3.0);
    s[1] = std::exp(-2.0);
    P.push_back(Q * s.asDiagonal() * Q.transpose() + 0.1 * rnd(d, d));
    U.push_back(rnd(d, nz));
    C.push_back(rnd(nz, d));
  }
  const Mat W = Mat::Identity(d, d), D = rnd(nz, nz);
  const Mat w = rnd(d, N);
  const Vec e = rnd(nz, 1);
  detail::CyclicChain chain;
  ASSERT_TRUE(chain.factor(P, U, W));
  Mat x;
  Vec z;
  ASSERT_TRUE(chain.solve(w, C, D, e, x, z));
  double worst = 0, scale = 0;
  for (int j = 0; j < N; ++j) {
    const Vec xn = j + 1 < N ? Vec(x.col(j + 1)) : Vec(W * x.col(0));
    const Vec r = P[static_cast<std::size_t>(j)] * x.col(j) - xn + U[static_cast<std::size_t>(j)] * z - w.col(j);
    worst = std::max(worst, r.lpNorm<Eigen::Infinity>());
    scale = std::max(scale, (P[static_cast<std::size_t>(j)] * x.col(j)).lpNorm<Eigen::Infinity>());
  }
  Vec side = D * z - e;
  for (int j = 0; j < N; ++j) side += C[static_cast<std::size_t>(j)] * x.col(j);
  EXPECT_LT(worst, 1e-12 * (1.0 + scale));
  EXPECT_LT(side.lpNorm<Eigen::Infinity>(), 1e-10 * (1.0 + x.lpNorm<Eigen::Infinity>()));
}

TEST(CycleContinuation, BautinFoldOfCyclesAtMinusOneQuarter) {
  // Stable outer cycle r^2 = (1 + sqrt(1 + 4λ)) / 2 at λ = -0.1, continued
  // down: it meets the unstable inner cycle in a fold at λ = -1/4 (r^2 = 1/2)
  // and the branch returns along the inner cycle.
  Bautin m(-0.1, 1.0);
  CycleContinuationOptions o;
  o.base.parameter = "lambda";
  o.base.target = -0.5;
  o.base.max_points = 60;
  const double r = std::sqrt((1 + std::sqrt(0.6)) / 2);
  const auto br = continue_cycle(m, (Vec(2) << r, 0.0).finished(), 2 * M_PI, o);
  ASSERT_FALSE(br.failed) << br.status;
  const auto lpc = of_type(br, "LPC");
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  EXPECT_EQ(br.special.size(), 1u);
  EXPECT_NEAR(lpc[0]->point.p, -0.25, 1e-9);
  EXPECT_NEAR(lpc[0]->point.amplitude, std::sqrt(0.5), 1e-6);
  EXPECT_LE(lpc[0]->distance, lpc[0]->tolerance);
  for (const auto& pt : br.points) {
    // Every point lies on one of the two known cycles with the known multiplier.
    const double r2 = pt.amplitude * pt.amplitude;
    EXPECT_NEAR(pt.p + r2 - r2 * r2, 0.0, 1e-6) << "lambda = " << pt.p;
    EXPECT_NEAR(pt.period, 2 * M_PI, 1e-8);
    const double mu = std::exp(2 * r2 * (1 - 2 * r2) * 2 * M_PI);
    const auto& fl = pt.floquet;
    EXPECT_NEAR(std::abs(fl.multipliers[fl.leading]), mu, 1e-6 * (1 + mu)) << "lambda = " << pt.p;
    EXPECT_EQ(pt.outside, r2 < 0.5 - 1e-3 ? 1 : r2 > 0.5 + 1e-3 ? 0 : pt.outside);
  }
  EXPECT_LT(br.points.back().amplitude * br.points.back().amplitude, 0.5);  // on the inner cycle
}

TEST(CycleContinuation, StuartLandauBranchFromItsHopfPoint) {
  StuartLandau m(-0.5, 1.0);
  const auto eq = continue_equilibrium(m, Vec::Zero(2), towards("lambda", 0.5));
  ASSERT_EQ(of_type(eq, "H").size(), 1u);
  CycleContinuationOptions o;
  o.base.parameter = "lambda";
  o.base.target = 1.0;
  const auto br = continue_cycle_from_hopf(m, *of_type(eq, "H")[0], o);
  ASSERT_TRUE(br.completed) << br.status;
  EXPECT_TRUE(br.special.empty());
  ASSERT_GT(br.points.size(), 5u);
  EXPECT_EQ(br.points.front().amplitude, 0.0);  // the Hopf point itself
  for (std::size_t k = 1; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
    EXPECT_NEAR(pt.amplitude, std::sqrt(pt.p), 1e-7) << pt.p;
    EXPECT_NEAR(pt.period, 2 * M_PI, 1e-9);
    EXPECT_NEAR(std::abs(pt.floquet.multipliers[pt.floquet.leading]),
                std::exp(-2 * pt.p * 2 * M_PI), 1e-7);
  }
  EXPECT_NEAR(br.points.back().p, 1.0, 1e-14);
}

TEST(CycleContinuation, C1DownBranchEndsAtTheSymmetricHopfPoint) {
  // Down in z0 from C1: PD, LPC, PD, then the rotating wave shrinks onto the
  // symmetric equilibrium at its double Hopf point. Every special point
  // against a second method: shooting with periodic-QR multipliers.
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 150.0);
  ASSERT_TRUE(br.completed) << br.status;
  ASSERT_TRUE(br.hopf_end.has_value()) << br.status;
  EXPECT_EQ(br.symmetry_order, 3);
  const auto pd = of_type(br, "PD");
  const auto lpc = of_type(br, "LPC");
  ASSERT_EQ(pd.size(), 2u) << br.status;
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  EXPECT_EQ(br.special.size(), 3u);
  for (const auto& sp : br.special) EXPECT_LE(sp.distance, sp.tolerance) << sp.type;
  for (const auto* sp : pd) {
    const double p2 = pd_by_multiple_shooting(m, "z0", *sp, 8);
    EXPECT_NEAR(sp->point.p, p2, 1e-7) << "PD near z0 = " << sp->point.p;
  }
  EXPECT_NEAR(lpc[0]->point.p, fold_by_shooting(m, "z0", *lpc[0]), 1e-7);
  // The end: the equilibrium branch's own Hopf point, found by a different
  // continuation, and the period 2π/ω there.
  const Vec sym = symmetric_equilibrium(m);
  const auto eq = continue_equilibrium(m, sym, towards("z0", 150.0));
  SpecialPoint const* h = nullptr;
  for (const auto* s : of_type(eq, "H"))
    if (std::abs(s->point.p - br.hopf_end->p_extrapolated) < 1.0) h = s;
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(h->multiplicity, 2);
  EXPECT_NEAR(br.hopf_end->p_extrapolated, h->point.p, 1e-7);
  EXPECT_NEAR(br.hopf_end->hopf.point.p, h->point.p, 1e-8);
  EXPECT_NEAR(br.hopf_end->period_extrapolated, 2 * std::numbers::pi / h->omega, 1e-7);
  EXPECT_EQ(br.hopf_end->pattern, "3");
  EXPECT_EQ(br.points.back().type, "H");
}

TEST(CycleContinuation, NoFalseSpecialPointsAtAnyMeshSize) {
  // Between z0 = 600 and 700 the rotating wave stays stable with no special
  // point; without mesh refinement and on meshes from crude to fine, full
  // or reduced by the symmetry, none may be reported.
  IsolatedNetwork m(preset("C1"));
  const AttractorResult a = c1_attractor(m);
  for (bool sym : {true, false})
    for (int N : {12, 24, 45, 90, 180}) {
      CycleContinuationOptions o = c1_options("z0", 700.0);
      o.use_symmetry = sym;
      o.intervals = N;
      o.max_intervals = N;
      o.mesh_tolerance = 1.0;
      const auto br = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
      EXPECT_TRUE(br.special.empty()) << N << " intervals, symmetry " << sym << ": "
                                      << br.special.size() << " special, first "
                                      << (br.special.empty() ? "" : br.special[0].type);
      if (br.completed) {
        for (const auto& pt : br.points) EXPECT_EQ(pt.outside, 0) << pt.p;
      }
      if (N >= 45) {
        EXPECT_TRUE(br.completed) << N << ": " << br.status;
      }
    }
}

TEST(CycleContinuation, FullAndSymmetryReducedCollocationAgree) {
  IsolatedNetwork m(preset("C1"));
  const AttractorResult a = c1_attractor(m);
  CycleContinuationOptions o = c1_options("z0", 650.0);
  const auto reduced = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
  o.use_symmetry = false;
  const auto full = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
  ASSERT_TRUE(reduced.completed && full.completed);
  EXPECT_EQ(reduced.symmetry_order, 3);
  EXPECT_EQ(full.symmetry_order, 1);
  const auto& r = reduced.points.back();
  const auto& f = full.points.back();
  EXPECT_EQ(r.p, 650.0);
  EXPECT_EQ(f.p, 650.0);
  EXPECT_NEAR(r.period, f.period, 1e-9);
  EXPECT_NEAR(r.amplitude, f.amplitude, 1e-6);
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(std::abs(r.floquet.multipliers[k]), std::abs(f.floquet.multipliers[k]),
                1e-8 * (1 + std::abs(f.floquet.multipliers[k])));
  // And the start period against shooting.
  EXPECT_NEAR(reduced.points.front().period, a.orbit.period, 1e-9);
}

TEST(CycleContinuation, PointsAtRequestedValuesAreExact) {
  IsolatedNetwork m(preset("C1"));
  const AttractorResult a = c1_attractor(m);
  CycleContinuationOptions o = c1_options("z0", 700.0);
  o.at = {620.0, 650.5, 681.25};
  const auto br = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
  ASSERT_TRUE(br.completed) << br.status;
  const auto uz = of_type(br, "UZ");
  ASSERT_EQ(uz.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(uz[k]->point.p, o.at[k]);
    EXPECT_LT(uz[k]->point.residual, 1e-8);
    // The same orbit as shooting finds there.
    const auto sh = shoot_at(m, "z0", o.at[k], uz[k]->point.x0, uz[k]->point.period);
    EXPECT_NEAR(sh.period, uz[k]->point.period, 1e-9);
  }
}

TEST(CycleContinuation, PeriodDoublingSwitchesOntoTheDoubledBranch) {
  IsolatedNetwork m(preset("C1"));
  const auto down = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(down, "PD");
  ASSERT_FALSE(pd.empty());
  CycleContinuationOptions o = c1_options("z0", 150.0);
  o.base.max_points = 12;
  const auto br = continue_cycle_from_special(m, *pd[0], o);
  ASSERT_FALSE(br.failed) << br.status;
  ASSERT_GE(br.points.size(), 6u);
  const double T = pd[0]->point.period;
  EXPECT_NEAR(br.points.front().period, 2 * T, 1e-9);
  // Away from the bifurcation the orbit is a genuine doubled one: half a
  // period on, it is not where it started.
  const auto& far = br.special.empty() ? br.points.back() : br.points[br.points.size() / 2];
  EXPECT_NEAR(far.period, 2 * T, 0.2 * T);
  const double p_far = far.p;
  const auto sh = shoot_at(m, "z0", p_far, far.x0, far.period);
  ASSERT_TRUE(sh.converged);
  Vec half = integrate_to(m, "z0", p_far, sh.x0, 0.5 * sh.period);
  EXPECT_GT((half - sh.x0).lpNorm<Eigen::Infinity>(), 1e-3);
  EXPECT_NEAR(sh.period, far.period, 1e-8);
}

// C1's z0 branch has two period doublings (z0 = 196.946 and 188.723): the
// doubled orbits form a bubble between them. From either one the doubled
// branch ends at the other, where its two halves become one orbit again,
// and the extrapolated end agrees with the PD the primary branch located.
TEST(CycleContinuation, DoubledBranchEndsAtThePrimarysOtherPeriodDoubling) {
  IsolatedNetwork m(preset("C1"));
  const auto down = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(down, "PD");
  ASSERT_EQ(pd.size(), 2u);
  for (int from = 0; from < 2; ++from) {
    const auto& other = *pd[1 - from];
    const auto br = continue_cycle_from_special(m, *pd[from], c1_options("z0", 150.0));
    ASSERT_TRUE(br.completed) << br.status;
    ASSERT_TRUE(br.doubling_end.has_value()) << br.status;
    const auto& e = *br.doubling_end;
    EXPECT_NEAR(e.p_extrapolated, other.point.p, 1e-7);
    EXPECT_NEAR(e.period_extrapolated, other.point.period, 1e-7);
    EXPECT_LT(e.half_shift, 0.02);
    // The primary's multiplier -1 is the doubled orbit's +1.
    EXPECT_LT(e.multiplier_distance, 1e-2);
    // On the way the bubble has its own fold and torus bifurcation, each
    // found once (the branch is not traversed twice).
    EXPECT_EQ(of_type(br, "LPC").size(), 1u);
    EXPECT_EQ(of_type(br, "NS").size(), 1u);
    for (const auto& pt : br.points) EXPECT_GE(pt.half_shift, 0.0);
  }
}


// The progress callback sees the share of the way to the target grow, up to
// the branch's farthest point: C1's z0 branch from 600 towards 150 folds at
// z0 = 188.21 and ends at the Hopf point 214.265.
TEST(CycleContinuation, ProgressReportsTheShareOfTheWayCovered) {
  IsolatedNetwork m(preset("C1"));
  const AttractorResult a = c1_attractor(m);
  CycleContinuationOptions o = c1_options("z0", 150.0);
  std::vector<double> seen;
  o.base.progress = [&](double f) { seen.push_back(f); };
  const auto br = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
  ASSERT_TRUE(br.hopf_end.has_value()) << br.status;
  ASSERT_GE(seen.size(), 10u);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k], seen[k - 1]);
  EXPECT_GE(seen.front(), 0.0);
  double lowest = INFINITY;
  for (const auto& pt : br.points) lowest = std::min(lowest, pt.p);
  EXPECT_LT(lowest, 189.0);
  const double far_share = (600.0 - lowest) / (600.0 - 150.0);
  EXPECT_LE(seen.back(), far_share + 1e-9);
  EXPECT_GT(seen.back(), far_share - 0.02);
}
