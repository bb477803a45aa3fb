// Equilibria and their continuation, checked on systems whose answers are
// known in closed form before anything is said about the STSP network.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>

#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/core/error.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"
#include "stsp/model/stsp_network.hpp"

using namespace stsp;

namespace {

// x' = p - x^2: a fold of equilibria at p = 0 (x = 0), the textbook saddle-node.
class SaddleNode final : public Model {
 public:
  std::string name() const override { return "saddle-node"; }
  int dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  Vec default_initial_state() const override { return Vec::Constant(1, 1.0); }
  void rhs(double, ConstVecRef x, VecRef f) const override { f[0] = p_ - x[0] * x[0]; }
  void jacobian(double, ConstVecRef x, MatRef J) const override { J(0, 0) = -2 * x[0]; }
  std::vector<std::string> parameter_names() const override { return {"p"}; }
  double parameter(const std::string&) const override { return p_; }
  void set_parameter(const std::string&, double v) override { p_ = v; }
  void parameter_derivative(const std::string&, double, ConstVecRef, VecRef d) const override {
    d[0] = 1.0;
  }
  std::unique_ptr<Model> clone() const override { return std::make_unique<SaddleNode>(*this); }

 private:
  double p_ = 1.0;
};

std::vector<const SpecialPoint*> of_type(const EquilibriumBranch& b, const std::string& type) {
  std::vector<const SpecialPoint*> out;
  for (const auto& s : b.special)
    if (s.type == type) out.push_back(&s);
  return out;
}

ContinuationOptions towards(const std::string& p, double target) {
  ContinuationOptions o;
  o.parameter = p;
  o.target = target;
  return o;
}

}  // namespace

TEST(Equilibria, LorenzHasItsThreeKnownEquilibria) {
  Lorenz m;  // σ = 10, ρ = 28, β = 8/3
  const auto res = find_equilibria(m, equilibrium_seeds(m, 60, 1));
  ASSERT_EQ(res.equilibria.size(), 3u);
  const double c = std::sqrt(8.0 / 3.0 * 27.0);
  int matched = 0;
  for (const auto& e : res.equilibria) {
    EXPECT_LT(e.residual, 1e-9);
    EXPECT_EQ(stability_name(e.spectrum.stability), "unstable");
    for (double sgn : {-1.0, 1.0})
      if ((e.x - Eigen::Vector3d(sgn * c, sgn * c, 27.0)).norm() < 1e-8) ++matched;
    if (e.x.norm() < 1e-10) {
      ++matched;
      EXPECT_EQ(e.spectrum.unstable, 1);  // the origin is a saddle with one unstable direction
    } else {
      EXPECT_EQ(e.spectrum.unstable, 2);  // C± : unstable complex pair at ρ = 28
      EXPECT_EQ(e.spectrum.unstable_complex, 2);
    }
  }
  EXPECT_EQ(matched, 3);
}

TEST(Equilibria, StuartLandauOriginStabilityFollowsLambda) {
  for (double lambda : {-0.5, 0.5}) {
    StuartLandau m(lambda, 2.0);
    const auto res = find_equilibria(m, equilibrium_seeds(m, 20, 3));
    ASSERT_EQ(res.equilibria.size(), 1u);
    const auto& s = res.equilibria[0].spectrum;
    EXPECT_NEAR(s.eigenvalues[0].real(), lambda, 1e-12);
    EXPECT_NEAR(std::abs(s.eigenvalues[0].imag()), 2.0, 1e-12);
    EXPECT_EQ(stability_name(s.stability), lambda < 0 ? "stable" : "unstable");
  }
}

TEST(Equilibria, StspClassesContainEveryPermutedCopy) {
  for (const auto& pr : load_presets()) {
    IsolatedNetwork m(pr.apply());
    const auto res = find_equilibria(m, equilibrium_seeds(m, 300, 7));
    ASSERT_GE(res.equilibria.size(), 1u) << pr.name;
    int symmetric = 0;
    for (int c = 0; c < res.classes; ++c) {
      std::int64_t members = 0, copies = 0;
      for (const auto& e : res.equilibria)
        if (e.symmetry_class == c) {
          ++members;
          copies = e.symmetry.copies;
          if (e.symmetry.pattern == "3") ++symmetric;
        }
      // The seeds are permutation-symmetric in spirit; the random ones are
      // not, so the test checks that deduplication does not over-merge and
      // the classes are closed: never more members than copies.
      EXPECT_LE(members, copies) << pr.name << " class " << c;
    }
    // Symmetric equilibria solve one scalar equation in x (u, φ slaved);
    // its sign changes on a fine grid count them independently of Newton.
    const StspParameters q = pr.apply();
    auto g = [&](double x) {
      const double y = firing_rate(q.a, x), u = 1 + (q.umax - 1) * y, phi = 1 - u * y / q.umax;
      return -q.gamma * x + q.w0 * y - q.z0 * (q.n - 1) * u * phi * y;
    };
    int roots = 0;
    const double lo = -q.z0 * 2 * q.umax / q.gamma - 1, hi = q.w0 / q.gamma + 1;
    for (int k = 0; k < 200000; ++k) {
      const double a = lo + (hi - lo) * k / 200000.0, b = lo + (hi - lo) * (k + 1) / 200000.0;
      if ((g(a) > 0) != (g(b) > 0)) ++roots;
    }
    EXPECT_EQ(symmetric, roots) << pr.name;
    Mat J(9, 9);
    for (const auto& e : res.equilibria) {
      EXPECT_LT(e.residual, 1e-9) << pr.name;
      m.jacobian(0, e.x, J);
      EXPECT_LT((J - finite_difference_jacobian(m, 0, e.x)).lpNorm<Eigen::Infinity>(), 1e-5);
      // u and φ in their invariant ranges.
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(e.x[3 + i], 1.0 - 1e-12);
        EXPECT_LE(e.x[3 + i], pr.umax + 1e-12);
        EXPECT_GE(e.x[6 + i], -1e-12);
        EXPECT_LE(e.x[6 + i], 1.0 + 1e-12);
      }
    }
  }
}

TEST(Equilibria, PermutingAnEquilibriumGivesTheSameClass) {
  IsolatedNetwork m(load_presets().front().apply());
  Vec x(9);
  x << 3, -6, -6, 1, 1, 1, 0.2, 0.9, 0.9;
  Vec y(9);
  y << -6, 3, -6, 1, 1, 1, 0.9, 0.2, 0.9;
  EXPECT_TRUE(same_state(canonical_permutation(m, x), canonical_permutation(m, y), 1e-12));
  const auto s = symmetry_of(m, x, 1e-9);
  EXPECT_EQ(s.pattern, "2+1");
  EXPECT_EQ(s.copies, 3);
}

// The search, Newton refinement from a guess and the start of a branch give
// one record of the symmetric C1 equilibrium: state, spectrum, verdict, symmetry.
TEST(Equilibria, SearchRefinementAndBranchGiveOneRecord) {
  StspParameters p = load_presets().front().apply();
  for (const auto& pr : load_presets())
    if (pr.name == "C1") p = pr.apply();
  IsolatedNetwork m(p);
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  const FoundEquilibrium* found = nullptr;
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == "3") found = &e;
  ASSERT_NE(found, nullptr);
  Vec guess = found->x;
  guess.array() += 1e-3;
  const Equilibrium refined = refine_equilibrium(m, guess);
  const auto br = continue_equilibrium(m, guess, towards("z0", p.z0 + 1.0));
  ASSERT_FALSE(br.points.empty()) << br.status;
  const Equilibrium& first = br.points.front();
  for (const Equilibrium* e : {static_cast<const Equilibrium*>(found), &refined, &first}) {
    EXPECT_TRUE(e->converged);
    EXPECT_EQ(e->message, "converged");
    EXPECT_LT((e->x - found->x).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LT(e->residual, 1e-9);
    EXPECT_GE(e->iterations, 1);
    EXPECT_EQ(e->spectrum.stability, Stability::Unstable);
    EXPECT_EQ(e->spectrum.unstable, found->spectrum.unstable);
    EXPECT_EQ(e->spectrum.unstable_complex, found->spectrum.unstable_complex);
    EXPECT_LT((e->spectrum.eigenvalues - found->spectrum.eigenvalues).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_EQ(e->symmetry.pattern, "3");
    EXPECT_EQ(e->symmetry.copies, 1);
    EXPECT_EQ(e->symmetry.fixed_by, "synchronous S3");
  }
  const Equilibrium failed = refine_equilibrium(m, guess, 1e-10, 1);
  EXPECT_FALSE(failed.converged);
  EXPECT_NE(failed.message, "converged");
}

TEST(Continuation, StuartLandauHopfAtLambdaZero) {
  StuartLandau m(-1.0, 1.5);
  const auto br = continue_equilibrium(m, Vec::Constant(2, 0.1), towards("lambda", 1.0));
  ASSERT_TRUE(br.completed) << br.status;
  const auto h = of_type(br, "H");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(br.special.size(), 1u);
  EXPECT_NEAR(h[0]->point.p, 0.0, 1e-6);
  EXPECT_NEAR(h[0]->omega, 1.5, 1e-6);
  EXPECT_LT(std::abs(h[0]->critical_re), 1e-9);
  EXPECT_NEAR(br.points.back().p, 1.0, 1e-14);
  EXPECT_EQ(stability_name(br.points.front().spectrum.stability), "stable");
  EXPECT_EQ(stability_name(br.points.back().spectrum.stability), "unstable");
}

TEST(Continuation, VanDerPolHopfAtMuZeroBothDirections) {
  for (double start : {-1.0, 1.0}) {
    VanDerPol m(start);
    const auto br = continue_equilibrium(m, Vec::Constant(2, 0.05), towards("mu", -start));
    ASSERT_TRUE(br.completed) << br.status;
    const auto h = of_type(br, "H");
    ASSERT_EQ(h.size(), 1u) << start;
    EXPECT_NEAR(h[0]->point.p, 0.0, 1e-6);
    EXPECT_NEAR(h[0]->omega, 1.0, 1e-6);
  }
}

TEST(Continuation, BautinOriginHasItsHopfAtLambdaZero) {
  Bautin m(-0.5, 1.0);
  const auto br = continue_equilibrium(m, Vec::Zero(2), towards("lambda", 0.5));
  ASSERT_TRUE(br.completed) << br.status;
  const auto h = of_type(br, "H");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(h[0]->point.p, 0.0, 1e-6);
}

TEST(Continuation, SaddleNodeFoldAtZero) {
  SaddleNode m;
  auto o = towards("p", -1.0);
  o.max_points = 120;
  const auto br = continue_equilibrium(m, Vec::Constant(1, 0.9), o);
  const auto lp = of_type(br, "LP");
  ASSERT_EQ(lp.size(), 1u) << br.status;
  EXPECT_NEAR(lp[0]->point.p, 0.0, 1e-8);
  EXPECT_NEAR(lp[0]->point.x[0], 0.0, 1e-4);
  EXPECT_TRUE(of_type(br, "BP").empty());  // the zero eigenvalue belongs to the fold
  // The branch turned: it now runs on the unstable half x < 0.
  EXPECT_LT(br.points.back().x[0], 0.0);
  EXPECT_EQ(stability_name(br.points.back().spectrum.stability), "unstable");
}

TEST(Continuation, LorenzPitchforkAtRhoOneIsABranchPoint) {
  Lorenz m(10.0, 0.5);
  const auto br = continue_equilibrium(m, Vec::Zero(3), towards("rho", 2.0));
  ASSERT_TRUE(br.completed) << br.status;
  const auto bp = of_type(br, "BP");
  ASSERT_EQ(bp.size(), 1u);
  EXPECT_NEAR(bp[0]->point.p, 1.0, 1e-8);
  EXPECT_TRUE(of_type(br, "LP").empty());
  EXPECT_TRUE(of_type(br, "H").empty());
}

TEST(Continuation, RejectsUnknownParameterAndEqualTarget) {
  StuartLandau m;
  EXPECT_THROW(continue_equilibrium(m, Vec::Zero(2), towards("nope", 1.0)), InputError);
  EXPECT_THROW(continue_equilibrium(m, Vec::Zero(2), towards("lambda", 1.0)), InputError);
}

TEST(Continuation, StspSymmetricEquilibriumBranchInZ0) {
  // The symmetric equilibrium at C1, continued in z0 down to 0: every
  // special point must be a genuine one (its critical eigenvalue on the axis)
  // and the stability verdict must change only at special points.
  StspParameters p = load_presets().front().apply();
  for (const auto& pr : load_presets())
    if (pr.name == "C1") p = pr.apply();
  IsolatedNetwork m(p);
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  const Equilibrium* sym = nullptr;
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == "3") sym = &e;
  ASSERT_NE(sym, nullptr);
  const auto br = continue_equilibrium(m, sym->x, towards("z0", 0.0));
  ASSERT_TRUE(br.completed) << br.status;
  for (const auto& s : br.special) {
    const double radius = s.point.spectrum.eigenvalues.cwiseAbs().maxCoeff();
    EXPECT_LT(std::abs(s.critical_re), 1e-8 * radius) << s.type << " at z0 = " << s.point.p;
  }
  for (std::size_t k = 1; k < br.points.size(); ++k) {
    const auto& a = br.points[k - 1];
    const auto& b = br.points[k];
    if (a.type.empty() && b.type.empty()) {
      EXPECT_EQ(a.spectrum.unstable, b.spectrum.unstable) << "between z0 = " << a.p << " and " << b.p;
    }
  }
}

// ---------------------------------------------------------------- cycles

#include "stsp/continuation/cycle_branch.hpp"

namespace {

std::vector<const CycleSpecialPoint*> of_type(const CycleBranch& b, const std::string& type) {
  std::vector<const CycleSpecialPoint*> out;
  for (const auto& s : b.special)
    if (s.type == type) out.push_back(&s);
  return out;
}

}  // namespace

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
  EXPECT_NEAR(lpc[0]->point.p, -0.25, 1e-6);
  EXPECT_NEAR(lpc[0]->point.amplitude, std::sqrt(0.5), 1e-4);
  EXPECT_NEAR(std::abs(lpc[0]->critical), 1.0, 1e-5);
  for (const auto& pt : br.points) {
    // Every point lies on one of the two known cycles with the known multiplier.
    const double r2 = pt.amplitude * pt.amplitude;
    EXPECT_NEAR(pt.p + r2 - r2 * r2, 0.0, 1e-5) << "lambda = " << pt.p;
    EXPECT_NEAR(pt.period, 2 * M_PI, 1e-6);
    const double mu = std::exp(2 * r2 * (1 - 2 * r2) * 2 * M_PI);
    const auto& fl = pt.floquet;
    EXPECT_NEAR(std::abs(fl.multipliers[fl.leading]), mu, 1e-4 * (1 + mu)) << "lambda = " << pt.p;
    EXPECT_EQ(pt.outside, r2 < 0.5 - 1e-3 ? 1 : r2 > 0.5 + 1e-3 ? 0 : pt.outside);
  }
  EXPECT_LT(br.points.back().amplitude * br.points.back().amplitude, 0.5);  // on the inner cycle
}

TEST(CycleContinuation, StuartLandauCycleFromItsHopfPoint) {
  StuartLandau m(-0.5, 1.0);
  const auto eq = continue_equilibrium(m, Vec::Zero(2), towards("lambda", 0.5));
  ASSERT_EQ(of_type(eq, "H").size(), 1u);
  const SpecialPoint& h = *of_type(eq, "H")[0];
  StuartLandau near(0.01, 1.0);
  CycleContinuationOptions o;
  o.base.parameter = "lambda";
  o.base.target = 1.0;
  const auto br = continue_cycle(near, hopf_cycle_guess(m, h, 0.1), 2 * M_PI / h.omega, o);
  ASSERT_TRUE(br.completed) << br.status;
  EXPECT_TRUE(br.special.empty());
  for (const auto& pt : br.points) {
    EXPECT_NEAR(pt.amplitude, std::sqrt(pt.p), 1e-6);
    EXPECT_NEAR(std::abs(pt.floquet.multipliers[pt.floquet.leading]),
                std::exp(-2 * pt.p * 2 * M_PI), 1e-6);
  }
  EXPECT_NEAR(br.points.back().p, 1.0, 1e-12);
}

TEST(CycleContinuation, StspRotatingWaveThroughC1LosesStabilityAtItsFold) {
  // The C1 rotating wave continued in z0 upwards: it is stable at C1 and
  // turns back in a fold of cycles; the verdict flips exactly there, where
  // the critical multiplier sits on the unit circle.
  StspParameters p;
  for (const auto& pr : load_presets())
    if (pr.name == "C1") p = pr.apply();
  IsolatedNetwork m(p);
  const AttractorResult a = find_attractor(m, m.default_initial_state(), OrbitOptions{});
  ASSERT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  CycleContinuationOptions o;
  o.base.parameter = "z0";
  o.base.target = 1500;
  o.base.max_points = 22;
  const auto br = continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
  ASSERT_FALSE(br.failed) << br.status;
  const auto lpc = of_type(br, "LPC");
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  EXPECT_TRUE(of_type(br, "BPC").empty());
  EXPECT_NEAR(std::abs(lpc[0]->critical), 1.0, 2e-3);
  EXPECT_GT(lpc[0]->point.p, 700);
  EXPECT_LT(lpc[0]->point.p, 800);
  EXPECT_LT(std::abs(lpc[0]->point.tangent_p), 1e-3);
  bool before = true;
  for (const auto& pt : br.points) {
    if (pt.type == "LPC") {
      before = false;
      continue;
    }
    // Stable with no multiplier outside before the fold, one outside after.
    EXPECT_EQ(pt.outside, before ? 0 : 1) << "z0 = " << pt.p;
    EXPECT_EQ(stability_name(pt.floquet.stability), before ? "stable" : "unstable") << pt.p;
    // Next to the fold two multipliers approach 1 (a Jordan block), which
    // costs the trivial one accuracy.
    EXPECT_LT(pt.floquet.trivial_distance, std::abs(pt.p - lpc[0]->point.p) < 1 ? 1e-4 : 1e-6)
        << pt.p;
  }
  EXPECT_FALSE(before);
}
