// Equilibria and their continuation, checked on systems whose answers are
// known in closed form before anything is said about the STSP network.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <fmt/format.h>

#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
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
      // Every copy, and no more: deduplication does not over-merge and
      // the permuted copies complete each class.
      EXPECT_EQ(members, copies) << pr.name << " class " << c;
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

// With few seeds a search reaches only some copies of a class; the
// permuted copies complete it, at random parameter points too, stable
// classes included.
TEST(Equilibria, EveryCopyOfEveryClassAtRandomParameterPoints) {
  Random rng(11);
  for (int k = 0; k < 20; ++k) {
    StspParameters q;
    q.w0 = rng.uniform(150, 300);
    q.z0 = rng.uniform(0, 800);
    q.umax = rng.uniform() < 0.5 ? 1.0 : 4.0;
    IsolatedNetwork m(q);
    const auto res = find_equilibria(m, equilibrium_seeds(m, 20, 3));
    std::map<int, std::int64_t> members, copies;
    for (const auto& e : res.equilibria) {
      ++members[e.symmetry_class];
      copies[e.symmetry_class] = e.symmetry.copies;
      EXPECT_LT(e.residual, 1e-9);
    }
    for (const auto& [c, n] : members)
      EXPECT_EQ(n, copies[c]) << "w0 " << q.w0 << " z0 " << q.z0 << " umax " << q.umax << " class " << c;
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

// The number of copies is N! / prod(k!) over the groups of equal neurons,
// exact while it fits in 64 bits and -1 beyond (a network of 100 neurons used
// to die of a division by zero here).
TEST(Equilibria, CopiesOfLargeNetworksAreExactOrFlagged) {
  auto copies = [](int n, int distinct) {
    StspParameters p;
    p.n = n;
    IsolatedNetwork m(p);
    Vec x(3 * n);
    for (int i = 0; i < n; ++i) {
      const double v = i < distinct ? -1.0 - i : 0.5;  // neurons >= distinct alike
      x[i] = v;
      x[n + i] = 1.0;
      x[2 * n + i] = 0.5;
    }
    return symmetry_of(m, x, 1e-9).copies;
  };
  EXPECT_EQ(copies(5, 2), 20);                          // 5! / 3!
  EXPECT_EQ(copies(20, 20), 2432902008176640000);       // 20!
  EXPECT_EQ(copies(21, 21), -1);                        // 21! > 2^63
  EXPECT_EQ(copies(100, 1), 100);                       // one neuron apart
  EXPECT_EQ(copies(100, 2), 9900);
  EXPECT_EQ(copies(66, 33), -1);
  EXPECT_EQ(copies(60, 4), 60LL * 59 * 58 * 57);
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

namespace {

IsolatedNetwork c1_network() {
  for (const auto& pr : load_presets())
    if (pr.name == "C1") return IsolatedNetwork(pr.apply());
  throw std::runtime_error("no preset C1");
}

// The equilibrium of the search with the given pattern and stability.
Vec equilibrium_with(const Model& m, const std::string& pattern, bool stable) {
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == pattern && (e.spectrum.unstable == 0) == stable) return e.x;
  throw std::runtime_error("no such equilibrium");
}

}  // namespace

// Down from the stable one-winner focus at C1 the count of unstable
// eigenvalues goes from 2 to 3 near z0 = 540.61 (a real eigenvalue through
// zero, next to an unstable complex pair): a branch point, located so that
// its eigenvalue is zero to rounding, and a second method agrees: Newton at
// fixed z0 just either side of it finds the count on each side.
TEST(Continuation, WinnerTakeAllBranchPointNearZ0_540IsFoundAndExact) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, equilibrium_with(m, "2+1", true), towards("z0", 0.0));
  const SpecialPoint* bp = nullptr;
  for (const auto* s : of_type(br, "BP"))
    if (std::abs(s->point.p - 540.61) < 0.1) bp = s;
  ASSERT_NE(bp, nullptr) << "no BP near z0 = 540.61; notes: " << br.notes.size();
  EXPECT_LE(std::abs(bp->critical_re), bp->tolerance);
  for (const double side : {-1.0, 1.0}) {
    IsolatedNetwork q = m;
    q.set_parameter("z0", bp->point.p + side * 1e-7 * bp->point.p);
    const auto e = newton_equilibrium(q, bp->point.x, {});
    ASSERT_TRUE(e.converged);
    Mat J(q.dim(), q.dim());
    q.jacobian(0.0, e.x, J);
    const auto s = analyse_spectrum(J);
    EXPECT_EQ(s.unstable, side > 0 ? 2 : 3) << "z0 " << (side > 0 ? "above" : "below");
  }
}

// Where the symmetric state's double real eigenvalue crosses zero (w0 near
// 57.1893, both copies of a 2+1 family branching off at once) there is one
// branch point of multiplicity 2, not two points.
TEST(Continuation, DoubleBranchPointIsOnePointWithItsMultiplicity) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, equilibrium_with(m, "3", false), towards("w0", 0.0));
  ASSERT_TRUE(br.completed) << br.status;
  const auto bps = of_type(br, "BP");
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_NEAR(bps[0]->point.p, 57.1893, 1e-3);
  EXPECT_EQ(bps[0]->multiplicity, 2);
  EXPECT_LE(std::abs(bps[0]->critical_re), bps[0]->tolerance);
}

// The crossing branch at Lorenz's pitchfork (rho = 1) is the pair of
// nontrivial equilibria x = y = ±sqrt(b (rho - 1)), z = rho - 1, one on
// each side.
TEST(Continuation, BranchSwitchingAtLorenzPitchforkFollowsTheNontrivialEquilibria) {
  Lorenz m(10.0, 0.5);  // sigma, rho; b = 8/3
  const double b = 8.0 / 3.0;
  const auto br = continue_equilibrium(m, Vec::Zero(3), towards("rho", 2.0));
  const auto bp = of_type(br, "BP");
  ASSERT_EQ(bp.size(), 1u);
  for (const int dir : {1, -1}) {
    const auto other = continue_equilibrium_from_bp(m, *bp[0], towards("rho", 2.0), dir);
    ASSERT_TRUE(other.completed) << other.status;
    const auto& end = other.points.back();
    EXPECT_NEAR(end.p, 2.0, 1e-12);
    EXPECT_NEAR(std::abs(end.x[0]), std::sqrt(b * (end.p - 1.0)), 1e-9);
    EXPECT_NEAR(end.x[1], end.x[0], 1e-9);
    EXPECT_NEAR(end.x[2], end.p - 1.0, 1e-9);
  }
}

// --at: a point exactly at each requested value, and nowhere else.
TEST(Continuation, EquilibriumPointsAtRequestedValuesAreExact) {
  IsolatedNetwork m = c1_network();
  auto o = towards("z0", 0.0);
  o.at = {500.0, 250.5, 1e6};
  const auto br = continue_equilibrium(m, equilibrium_with(m, "3", false), o);
  // The branch folds, so it passes a value as often as its other points
  // straddle it.
  std::vector<double> ps;
  for (const auto& pt : br.points)
    if (pt.type != "UZ") ps.push_back(pt.p);
  int crossings = 0;
  for (std::size_t k = 1; k < ps.size(); ++k)
    for (const double v : {500.0, 250.5})
      if ((ps[k - 1] - v) * (ps[k] - v) < 0) ++crossings;
  const auto uz = of_type(br, "UZ");
  EXPECT_GE(uz.size(), 2u);
  EXPECT_EQ(static_cast<int>(uz.size()), crossings);
  for (const auto* s : uz) {
    EXPECT_TRUE(s->point.p == 500.0 || s->point.p == 250.5) << s->point.p;
    IsolatedNetwork q = m;
    q.set_parameter("z0", s->point.p);
    Vec f(q.dim());
    q.rhs(0.0, s->point.x, f);
    EXPECT_LT(f.lpNorm<Eigen::Infinity>(), 1e-9);
  }
}
