// Two-parameter curves of Hopf points and folds, and the normal-form
// coefficients on them, checked on normal forms whose curves and
// codimension-two points are known in closed form, then on the STSP network
// against one-parameter branches at other fixed values.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "curve_system.hpp"
#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"
#include "stsp/model/stsp_network.hpp"

using namespace stsp;

namespace {

// A polynomial test system in two parameters "a" and "b": rhs, analytic
// Jacobian and parameter derivatives given as functions of (x, a, b).
class Poly final : public Model {
 public:
  using Rhs = std::function<void(const Vec&, double, double, Vec&)>;
  using Jac = std::function<void(const Vec&, double, double, Mat&)>;
  Poly(int n, Rhs f, Jac J, double a, double b) : n_(n), f_(std::move(f)), J_(std::move(J)), a_(a), b_(b) {}
  std::string name() const override { return "poly"; }
  int dim() const override { return n_; }
  std::vector<std::string> state_names() const override {
    std::vector<std::string> s;
    // (Appending avoids GCC 12's false -Wrestrict on "x" + std::to_string.)
    for (int i = 1; i <= n_; ++i) s.push_back(std::string("x").append(std::to_string(i)));
    return s;
  }
  Vec default_initial_state() const override { return Vec::Zero(n_); }
  void rhs(double, ConstVecRef x, VecRef f) const override {
    Vec out(n_);
    f_(Vec(x), a_, b_, out);
    f = out;
  }
  void jacobian(double, ConstVecRef x, MatRef J) const override {
    Mat out(n_, n_);
    J_(Vec(x), a_, b_, out);
    J = out;
  }
  std::vector<std::string> parameter_names() const override { return {"a", "b"}; }
  double parameter(const std::string& p) const override { return p == "a" ? a_ : b_; }
  void set_parameter(const std::string& p, double v) override { (p == "a" ? a_ : b_) = v; }
  void parameter_derivative(const std::string& p, double, ConstVecRef x, VecRef d) const override {
    // Central differences in the parameter: the test systems are polynomial
    // of degree one in a and b, where these are exact to rounding.
    Poly q = *this;
    const double h = 1e-3;
    Vec fp(n_), fm(n_);
    q.set_parameter(p, parameter(p) + h);
    q.rhs(0, x, fp);
    q.set_parameter(p, parameter(p) - h);
    q.rhs(0, x, fm);
    d = (fp - fm) / (2 * h);
  }
  std::unique_ptr<Model> clone() const override { return std::make_unique<Poly>(*this); }

 private:
  int n_;
  Rhs f_;
  Jac J_;
  double a_, b_;
};

const SpecialPoint& first_of(const EquilibriumBranch& br, const std::string& type) {
  for (const auto& s : br.special)
    if (s.type == type) return s;
  throw std::runtime_error("no " + type + " on the branch: " + br.status);
}

std::vector<const Codim2Point*> of_type(const BifurcationCurve& cv, const std::string& type) {
  std::vector<const Codim2Point*> out;
  for (const auto& s : cv.special)
    if (s.type == type) out.push_back(&s);
  return out;
}

CurveOptions curve_options(const std::string& type, const std::string& p, const std::string& vary,
                           double target) {
  CurveOptions o;
  o.type = type;
  o.parameter = p;
  o.vary = vary;
  o.target = target;
  return o;
}

ContinuationOptions towards(const std::string& p, double target) {
  ContinuationOptions o;
  o.parameter = p;
  o.target = target;
  return o;
}

// x' = a + b x - x^3, y' = -y: folds on 27 a^2 = 4 b^3, a cusp at a = b = 0.
Poly cusp_system(double a0, double b0) {
  return Poly(
      2,
      [](const Vec& x, double a, double b, Vec& f) {
        f[0] = a + b * x[0] - x[0] * x[0] * x[0];
        f[1] = -x[1];
      },
      [](const Vec& x, double, double b, Mat& J) {
        J << b - 3 * x[0] * x[0], 0, 0, -1;
      },
      a0, b0);
}

// Bogdanov-Takens normal form x' = y, y' = a + b y + x^2 + x y: folds on
// a = 0 (x = 0), Hopf points on a = -b^2 (x = -b, b > 0, ω^2 = 2 b), the
// Bogdanov-Takens point at a = b = 0.
Poly bt_system(double a0, double b0) {
  return Poly(
      2,
      [](const Vec& x, double a, double b, Vec& f) {
        f[0] = x[1];
        f[1] = a + b * x[1] + x[0] * x[0] + x[0] * x[1];
      },
      [](const Vec& x, double, double b, Mat& J) {
        J << 0, 1, 2 * x[0] + x[1], b + x[0];
      },
      a0, b0);
}

// Fold-Hopf: x' = a + x^2 + y^2 + z^2, (y + i z)' = (b + x + i)(y + i z):
// folds on a = 0 with the pair's real part b, Hopf points on b = -x,
// a = -b^2; the zero-Hopf point at a = b = 0.
Poly zh_system(double a0, double b0) {
  return Poly(
      3,
      [](const Vec& x, double a, double b, Vec& f) {
        f[0] = a + x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        f[1] = (b + x[0]) * x[1] - x[2];
        f[2] = x[1] + (b + x[0]) * x[2];
      },
      [](const Vec& x, double, double b, Mat& J) {
        J << 2 * x[0], 2 * x[1], 2 * x[2], x[1], b + x[0], -1, x[2], 1, b + x[0];
      },
      a0, b0);
}

// The Bautin normal form z' = (a + i) z + b |z|^2 z - |z|^4 z: Hopf points
// on a = 0 with l1 = 2 b in Kuznetsov's normalisation (<q,q> = 1 makes
// z = sqrt 2 times the normal-form coordinate), generalised Hopf at b = 0.
Poly bautin_system(double a0, double b0) {
  return Poly(
      2,
      [](const Vec& x, double a, double b, Vec& f) {
        const double r2 = x[0] * x[0] + x[1] * x[1];
        const double g = a + b * r2 - r2 * r2;
        f[0] = g * x[0] - x[1];
        f[1] = x[0] + g * x[1];
      },
      [](const Vec& x, double a, double b, Mat& J) {
        const double r2 = x[0] * x[0] + x[1] * x[1];
        const double g = a + b * r2 - r2 * r2;
        const double dg = b - 2 * r2;  // dg/d(r2)
        J << g + 2 * x[0] * x[0] * dg, -1 + 2 * x[0] * x[1] * dg, 1 + 2 * x[0] * x[1] * dg,
            g + 2 * x[1] * x[1] * dg;
      },
      a0, b0);
}

}  // namespace

// Stuart-Landau z' = (λ + iω) z - |z|^2 z: in Kuznetsov's normalisation
// (<q,q> = 1, so z = sqrt 2 times the normal-form coordinate) l1 = -2/ω.
TEST(NormalForm, StuartLandauFirstLyapunovCoefficientIsMinusTwoOverOmega) {
  for (double omega : {1.0, 2.5}) {
    StuartLandau m(0.0, omega);
    const auto l1 = first_lyapunov_coefficient(m, Vec::Zero(2), omega);
    ASSERT_TRUE(l1.has_value());
    EXPECT_NEAR(*l1, -2.0 / omega, 1e-7) << "omega " << omega;
  }
}

// A planar system with quadratic and cubic terms, x' = -ω y + f, y' = ω x + g:
// l1 = 2 a / ω with a from the closed formula of Guckenheimer and Holmes
// (eq. 3.4.11), which checks the B-terms of the n-dimensional formula.
TEST(NormalForm, PlanarFirstLyapunovCoefficientMatchesTheClosedFormula) {
  const double w = 1.7;
  const double a1 = 0.3, a2 = -0.7, a3 = 0.4, b1 = 0.2, b2 = -0.5;
  const double c1 = 0.6, c2 = 0.25, c3 = -0.35, d1 = 0.15, d2 = -0.3;
  Poly m(
      2,
      [=](const Vec& x, double, double, Vec& f) {
        const double X = x[0], Y = x[1];
        f[0] = -w * Y + a1 * X * X + a2 * X * Y + a3 * Y * Y + b1 * X * X * X + b2 * X * Y * Y;
        f[1] = w * X + c1 * X * X + c2 * X * Y + c3 * Y * Y + d1 * X * X * Y + d2 * Y * Y * Y;
      },
      [=](const Vec& x, double, double, Mat& J) {
        const double X = x[0], Y = x[1];
        J << 2 * a1 * X + a2 * Y + 3 * b1 * X * X + b2 * Y * Y,
            -w + a2 * X + 2 * a3 * Y + 2 * b2 * X * Y,
            w + 2 * c1 * X + c2 * Y + 2 * d1 * X * Y,
            c2 * X + 2 * c3 * Y + d1 * X * X + 3 * d2 * Y * Y;
      },
      0, 0);
  const double fxxx = 6 * b1, fxyy = 2 * b2, gxxy = 2 * d1, gyyy = 6 * d2;
  const double fxx = 2 * a1, fxy = a2, fyy = 2 * a3, gxx = 2 * c1, gxy = c2, gyy = 2 * c3;
  const double a = (fxxx + fxyy + gxxy + gyyy) / 16 +
                   (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16 * w);
  const auto l1 = first_lyapunov_coefficient(m, Vec::Zero(2), w);
  ASSERT_TRUE(l1.has_value());
  EXPECT_NEAR(*l1, 2 * a / w, 1e-6 * std::abs(2 * a / w) + 1e-9);
}

// The fold curve of x' = a + b x - x^3 is 27 a^2 = 4 b^3 (x = -sqrt(b / 3)
// at a = 2 (b / 3)^(3/2)), turning back at the cusp, the origin, where the
// fold coefficient a = -3 x vanishes. The start is the fold at b = 1 to four
// digits: the curve's first Newton solve takes it from there.
TEST(Curve, FoldCurveOfTheCuspNormalFormPassesTheCusp) {
  Poly m = cusp_system(0.3849, 1.0);
  SpecialPoint lp;
  lp.type = "LP";
  lp.point.p = 0.3849;
  lp.point.x = Vec(Eigen::Vector2d(-0.5774, 0.0));
  const auto cv = continue_curve(m, lp, curve_options("LP", "a", "b", -1.0));
  // b turns at the cusp, so the curve never reaches b = -1: it leaves the
  // window on the upper fold, x > 0.
  EXPECT_FALSE(cv.failed) << cv.status;
  EXPECT_GT(cv.points.back().x[0], 0.5);
  for (const auto& pt : cv.points) {
    EXPECT_NEAR(27 * pt.p * pt.p, 4 * pt.q * pt.q * pt.q, 1e-8) << "at b = " << pt.q;
    // (Its sign follows the orientation of the null vector.)
    EXPECT_NEAR(std::abs(pt.coefficient), 3 * std::abs(pt.x[0]), 1e-6) << "at b = " << pt.q;
  }
  const auto cps = of_type(cv, "CP");
  ASSERT_EQ(cps.size(), 1u);
  EXPECT_NEAR(cps[0]->point.p, 0.0, 1e-7);
  EXPECT_NEAR(cps[0]->point.q, 0.0, 1e-7);
  EXPECT_LE(std::abs(cps[0]->check), cps[0]->tolerance);
  EXPECT_TRUE(of_type(cv, "BT").empty());
  EXPECT_TRUE(of_type(cv, "ZH").empty());
}

// On the fold curve a = 0 of the Bogdanov-Takens normal form the second
// eigenvalue (the trace, b) reaches zero at b = 0: two zero eigenvalues.
TEST(Curve, FoldCurveMeetsBogdanovTakensWithTwoZeroEigenvalues) {
  Poly m = bt_system(-1.0, 1.0);
  const auto br = continue_equilibrium(m, Vec(Eigen::Vector2d(-1.0, 0.0)), towards("a", 1.0));
  const auto cv = continue_curve(m, first_of(br, "LP"), curve_options("LP", "a", "b", -1.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  const auto bts = of_type(cv, "BT");
  ASSERT_EQ(bts.size(), 1u);
  EXPECT_NEAR(bts[0]->point.q, 0.0, 1e-7);
  EXPECT_NEAR(bts[0]->point.p, 0.0, 1e-9);
  for (Eigen::Index k = 0; k < 2; ++k)
    EXPECT_LE(std::abs(bts[0]->point.spectrum.eigenvalues[k]), 1e-6);
}

// The Hopf curve of the same system is a = -b^2 with ω^2 = 2 b; towards
// b = 0 the pair becomes the double zero eigenvalue and the curve ends.
TEST(Curve, HopfCurveOfBogdanovTakensNormalFormIsTheParabola) {
  Poly m = bt_system(-1.0, 1.0);
  const auto br = continue_equilibrium(m, Vec(Eigen::Vector2d(-1.0, 0.0)), towards("a", -0.5));
  const auto& h = first_of(br, "H");
  EXPECT_NEAR(h.point.p, -1.0, 1e-9);
  const auto cv = continue_curve(m, h, curve_options("H", "a", "b", 0.05));
  ASSERT_TRUE(cv.completed) << cv.status;
  for (const auto& pt : cv.points) {
    EXPECT_NEAR(pt.p, -pt.q * pt.q, 1e-9);
    EXPECT_NEAR(pt.omega, std::sqrt(2 * pt.q), 1e-8);
    EXPECT_LE(std::abs(pt.critical_re), 1e-9);
  }
}

// Past b = 0 the same curve goes on through the Bogdanov-Takens point: with
// κ = ω^2 as the unknown the defining system stays regular there, and for
// b < 0 the points are neutral saddles (eigenvalues ±sqrt(2|b|)), κ = 2 b on
// a = -b^2 throughout. The BT is where κ changes sign, at a = b = 0, and the
// fold curve's BT (a second eigenvalue at zero) is the same point.
TEST(Curve, HopfCurveOfBogdanovTakensNormalFormPassesBTIntoNeutralSaddles) {
  Poly m = bt_system(-1.0, 1.0);
  const auto br = continue_equilibrium(m, Vec(Eigen::Vector2d(-1.0, 0.0)), towards("a", -0.5));
  const auto cv = continue_curve(m, first_of(br, "H"), curve_options("H", "a", "b", -1.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  int saddles = 0;
  for (const auto& pt : cv.points) {
    EXPECT_NEAR(pt.p, -pt.q * pt.q, 1e-9) << "at b = " << pt.q;
    EXPECT_NEAR(pt.kappa, 2 * pt.q, 1e-8) << "at b = " << pt.q;
    if (std::abs(pt.q) > 1e-6) {
      EXPECT_EQ(pt.neutral_saddle, pt.q < 0) << "at b = " << pt.q;
    }
    saddles += pt.neutral_saddle ? 1 : 0;
    // The eigenvalues of a neutral saddle are opposite reals.
    if (pt.q < -1e-3) {
      EXPECT_LE(std::abs(pt.critical_re), 1e-9) << "at b = " << pt.q;
    }
  }
  EXPECT_GT(saddles, 3);
  EXPECT_NEAR(cv.points.back().q, -1.0, 1e-12);
  const auto bts = of_type(cv, "BT");
  ASSERT_EQ(bts.size(), 1u);
  EXPECT_EQ(bts[0]->check_name, "kappa");
  EXPECT_LE(std::abs(bts[0]->check), bts[0]->tolerance);
  EXPECT_NEAR(bts[0]->point.p, 0.0, 1e-9);
  EXPECT_NEAR(bts[0]->point.q, 0.0, 1e-8);
  // No Hopf test function fires on the neutral saddles.
  EXPECT_TRUE(of_type(cv, "GH").empty());
  EXPECT_TRUE(of_type(cv, "ZH").empty());
  EXPECT_TRUE(of_type(cv, "HH").empty());
}

namespace {

// A three-dimensional system with a Bogdanov-Takens point off the origin of
// the parameter plane and off the coordinate axes, whose position is not
// known in closed form: the BT normal form with a stable third coordinate
// fed by x1^2 and fed back, and the state shifted. Its H and LP curves
// compute the BT independently.
Poly bt3_system(double a0, double b0) {
  return Poly(
      3,
      [](const Vec& x, double a, double b, Vec& f) {
        const double X = x[0] - 0.3, Y = x[1], Z = x[2];
        f[0] = Y + 0.2 * Z;
        f[1] = (a - 0.2 + 0.1 * b) + (b - 0.3) * Y + X * X + X * Y + 0.5 * Z;
        f[2] = -2 * Z + X * X + 0.3 * a * X;
      },
      [](const Vec& x, double a, double b, Mat& J) {
        const double X = x[0] - 0.3, Y = x[1];
        J << 0, 1, 0.2, 2 * X + Y, b - 0.3 + X, 0.5, 2 * X + 0.3 * a, 0, -2;
      },
      a0, b0);
}

}  // namespace

TEST(Curve, BogdanovTakensOnTheHopfCurveAgreesWithTheFoldCurvesTo1e7) {
  // At (a, b) = (-2, 1) the equilibrium near x1 = -1.1 is stable; as a
  // grows it loses stability at a Hopf point, and there is a fold further on.
  Poly m = bt3_system(-2.0, 1.0);
  const auto eq = newton_equilibrium(m, Vec(Eigen::Vector3d(-1.1, 0.0, 0.9)), {});
  ASSERT_TRUE(eq.converged);
  const auto br = continue_equilibrium(m, eq.x, towards("a", 1.0));
  const auto hc = continue_curve(m, first_of(br, "H"), curve_options("H", "a", "b", -0.5));
  ASSERT_TRUE(hc.completed) << hc.status;
  const auto hbt = of_type(hc, "BT");
  ASSERT_EQ(hbt.size(), 1u) << hc.status;
  EXPECT_LE(std::abs(hbt[0]->check), hbt[0]->tolerance);
  const auto lc = continue_curve(m, first_of(br, "LP"), curve_options("LP", "a", "b", -0.5));
  ASSERT_TRUE(lc.completed) << lc.status;
  const auto lbt = of_type(lc, "BT");
  ASSERT_EQ(lbt.size(), 1u) << lc.status;
  EXPECT_NEAR(hbt[0]->point.p, lbt[0]->point.p, 1e-7);
  EXPECT_NEAR(hbt[0]->point.q, lbt[0]->point.q, 1e-7);
  // The BT is not at a trivial place, and both eigenvalues are at zero.
  EXPECT_GT(std::abs(hbt[0]->point.q), 1e-2);
  for (Eigen::Index k = 0; k < 3; ++k) {
    const double l = std::abs(hbt[0]->point.spectrum.eigenvalues[k]);
    if (l < 0.1) {
      EXPECT_LE(l, 1e-6);
    }
  }
  // Past it, neutral saddles: opposite real eigenvalues ±sqrt(-κ).
  for (const auto& pt : hc.points) {
    if (!pt.neutral_saddle || pt.kappa > -1e-3) continue;
    const double mu = std::sqrt(-pt.kappa);
    int found = 0;
    for (Eigen::Index k = 0; k < 3; ++k) {
      const auto l = pt.spectrum.eigenvalues[k];
      if (std::abs(l.imag()) < 1e-12 && std::abs(std::abs(l.real()) - mu) < 1e-8) ++found;
    }
    EXPECT_EQ(found, 2) << "at b = " << pt.q;
  }
}

// The analytic Jacobians of the extended systems (H with κ, and LP) against
// central differences of the systems themselves, at a point off the curve
// with normalisation vectors in general position.
TEST(Curve, ExtendedSystemJacobiansMatchFiniteDifferences) {
  Poly m = bt3_system(-0.4, 0.7);
  for (const bool hopf : {true, false}) {
    detail::CurveSystem sys(m, "a", "b", hopf, 0.8, 1.7);
    const int n = 3, N = sys.size();
    Vec y(N);
    for (int i = 0; i < N; ++i) y[i] = 0.3 + 0.17 * i - 0.05 * i * i;
    sys.set_normalisation(Vec(Eigen::Vector3d(0.4, -1.1, 0.7)),
                          hopf ? Vec(Eigen::Vector3d(-0.2, 0.5, 0.9)) : Vec());
    Vec F;
    Mat A;
    ASSERT_TRUE(sys.eval(y, F, &A));
    ASSERT_EQ(A.rows(), N - 1);
    ASSERT_EQ(A.cols(), N);
    Mat D(N - 1, N);
    for (int j = 0; j < N; ++j) {
      const double h = 1e-5;
      Vec yp = y, ym = y, Fp, Fm;
      yp[j] += h;
      ym[j] -= h;
      ASSERT_TRUE(sys.eval(yp, Fp, nullptr));
      ASSERT_TRUE(sys.eval(ym, Fm, nullptr));
      D.col(j) = (Fp - Fm) / (2 * h);
    }
    EXPECT_LE((A - D).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, D.lpNorm<Eigen::Infinity>()))
        << (hopf ? "H" : "LP") << "\nanalytic\n" << A << "\ndifferences\n" << D;
    (void)n;
  }
}

// Fold-Hopf: on the fold curve a = 0 the pair b ± i crosses at b = 0; on the
// Hopf curve a = -b^2 the real eigenvalue 2x = -2b does.
TEST(Curve, FoldAndHopfCurvesMeetAtTheZeroHopfPoint) {
  {
    Poly m = zh_system(-1.0, 1.0);
    const auto br = continue_equilibrium(m, Vec(Eigen::Vector3d(-1.0, 0, 0)), towards("a", 1.0));
    const auto cv = continue_curve(m, first_of(br, "LP"), curve_options("LP", "a", "b", -1.0));
    ASSERT_TRUE(cv.completed) << cv.status;
    const auto zh = of_type(cv, "ZH");
    ASSERT_EQ(zh.size(), 1u);
    EXPECT_NEAR(zh[0]->point.q, 0.0, 1e-8);
    EXPECT_LE(std::abs(zh[0]->check), zh[0]->tolerance);
  }
  {
    Poly m = zh_system(-1.0, 1.0);  // Hopf at x = -1 (a = -1) for b = 1
    const auto br = continue_equilibrium(m, Vec(Eigen::Vector3d(-1.0, 0, 0)), towards("a", -0.5));
    const auto& h = first_of(br, "H");
    const auto cv = continue_curve(m, h, curve_options("H", "a", "b", -1.0));
    ASSERT_TRUE(cv.completed) << cv.status;
    const auto zh = of_type(cv, "ZH");
    ASSERT_EQ(zh.size(), 1u);
    EXPECT_NEAR(zh[0]->point.q, 0.0, 1e-8);
    EXPECT_NEAR(zh[0]->point.p, 0.0, 1e-8);
    EXPECT_LE(std::abs(zh[0]->check), zh[0]->tolerance);
    for (const auto& pt : cv.points) EXPECT_NEAR(pt.p, -pt.q * pt.q, 1e-9);
  }
}

// Bautin: along the Hopf curve a = 0, l1 = 2 b, and the generalised Hopf
// point is b = 0.
TEST(Curve, HopfCurveOfBautinNormalFormHasGeneralisedHopfWhereL1Vanishes) {
  Poly m = bautin_system(-0.5, 1.0);
  const auto br = continue_equilibrium(m, Vec::Zero(2), towards("a", 0.5));
  const auto cv = continue_curve(m, first_of(br, "H"), curve_options("H", "a", "b", -1.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  for (const auto& pt : cv.points) {
    EXPECT_NEAR(pt.p, 0.0, 1e-10);
    EXPECT_NEAR(pt.coefficient, 2 * pt.q, 1e-6);
  }
  const auto gh = of_type(cv, "GH");
  ASSERT_EQ(gh.size(), 1u);
  EXPECT_NEAR(gh[0]->point.q, 0.0, 1e-7);
  EXPECT_LE(std::abs(gh[0]->check), gh[0]->tolerance);
}

namespace {

IsolatedNetwork c1_network() {
  for (const auto& pr : load_presets())
    if (pr.name == "C1") return IsolatedNetwork(pr.apply());
  throw std::runtime_error("no preset C1");
}

Vec stable_focus(const Model& m) {
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == "2+1" && e.spectrum.unstable == 0) return e.x;
  throw std::runtime_error("no stable 2+1 equilibrium");
}

// The start `stsp continue --branch equilibrium` takes: the least unstable
// equilibrium of its seeded search.
Vec least_unstable(const Model& m) {
  const auto res = find_equilibria(m, equilibrium_seeds(m, 200, 1));
  if (res.equilibria.empty()) throw std::runtime_error("no equilibrium");
  const FoundEquilibrium* best = &res.equilibria.front();
  for (const auto& e : res.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  return best->x;
}

}  // namespace

// The Hopf point of the stable one-winner focus at C1 (z0 = 585.216,
// w0 = 190) followed in w0: at two other values of w0 a one-parameter
// branch in z0 from the curve's state finds its Hopf point at the curve's
// z0 to 1e-7.
TEST(Curve, NetworkHopfCurvePassesTheOneParameterHopfPoints) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, stable_focus(m), towards("z0", 500.0));
  const auto& h = first_of(br, "H");
  EXPECT_NEAR(h.point.p, 585.216, 1e-3);
  auto o = curve_options("H", "z0", "w0", 230.0);
  o.at = {170.0, 210.0};
  // Down to 170 then up: two runs from the same start.
  for (const double target : {170.0, 230.0}) {
    o.target = target;
    const auto cv = continue_curve(m, h, o);
    ASSERT_TRUE(cv.completed) << cv.status;
    const auto uz = of_type(cv, "UZ");
    ASSERT_EQ(uz.size(), 1u);
    const auto& pt = uz[0]->point;
    IsolatedNetwork q = m;
    q.set_parameter("w0", pt.q);
    q.set_parameter("z0", pt.p + 5.0);
    const auto one = continue_equilibrium(q, pt.x, towards("z0", pt.p - 5.0));
    const auto& h1 = first_of(one, "H");
    EXPECT_NEAR(h1.point.p, pt.p, 1e-7) << "at w0 = " << pt.q;
    EXPECT_NEAR(h1.omega, pt.omega, 1e-7);
  }
}

// The symmetric state's Hopf point is double (Z3): a curve of simple Hopf
// points cannot start there, and it says so.
TEST(Curve, DoubleHopfPointOfTheSymmetricStateIsRefused) {
  IsolatedNetwork m = c1_network();
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  Vec x;
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == "3") x = e.x;
  ASSERT_GT(x.size(), 0);
  const auto br = continue_equilibrium(m, x, towards("z0", 150.0));
  const auto& h = first_of(br, "H");
  EXPECT_EQ(h.multiplicity, 2);
  EXPECT_THROW(continue_curve(m, h, curve_options("H", "z0", "w0", 250.0)), InputError);
}

// The first fold met going down in z0 from C1's focus (z0 = 191.0256 at
// w0 = 190) followed in w0: at w0 = 170 and 210 the same one-parameter
// branch (from the least unstable equilibrium down to z0 = 0) has a fold at the curve's
// z0 to 1e-7.
TEST(Curve, NetworkFoldCurvePassesTheOneParameterFolds) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, stable_focus(m), towards("z0", 0.0));
  const auto& lp = first_of(br, "LP");
  EXPECT_NEAR(lp.point.p, 191.0256, 1e-3);
  auto o = curve_options("LP", "z0", "w0", 150.0);
  o.at = {170.0, 210.0};
  for (const double target : {150.0, 250.0}) {
    o.target = target;
    const auto cv = continue_curve(m, lp, o);
    ASSERT_TRUE(cv.completed) << cv.status;
    const auto uz = of_type(cv, "UZ");
    ASSERT_EQ(uz.size(), 1u);
    const auto& pt = uz[0]->point;
    EXPECT_LE(std::abs(pt.critical_re), 1e-8);
    // The plain one-parameter branch at that w0, as `stsp continue` runs it.
    IsolatedNetwork q = m;
    q.set_parameter("w0", pt.q);
    const auto one = continue_equilibrium(q, least_unstable(q), towards("z0", 0.0));
    double nearest = INFINITY;
    for (const auto& s1 : one.special)
      if (s1.type == "LP" && std::abs(s1.point.p - pt.p) < std::abs(nearest - pt.p)) nearest = s1.point.p;
    EXPECT_NEAR(nearest, pt.p, 1e-7) << "at w0 = " << pt.q;
  }
}

// On the Hopf curve of C1's focus a real eigenvalue crosses zero near
// (z0, w0) = (573.28, 192.03): a zero-Hopf point, where the curve's state
// has both a zero eigenvalue and the pair on the axis, and a second method
// agrees: the one-parameter z0 branch at that w0 has its Hopf point at the
// curve's z0, and the model's own f and J at the point are an equilibrium
// with the zero eigenvalue (Newton does not apply: J is singular there).
TEST(Curve, NetworkZeroHopfPointHasAZeroEigenvalueAndThePair) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, stable_focus(m), towards("z0", 500.0));
  const auto cv = continue_curve(m, first_of(br, "H"), curve_options("H", "z0", "w0", 250.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  const auto zh = of_type(cv, "ZH");
  ASSERT_EQ(zh.size(), 1u);
  const auto& pt = zh[0]->point;
  EXPECT_NEAR(pt.p, 573.2797, 1e-3);
  const double radius = pt.spectrum.eigenvalues.cwiseAbs().maxCoeff();
  double zero = INFINITY, pair = INFINITY;
  for (Eigen::Index k = 0; k < pt.spectrum.eigenvalues.size(); ++k) {
    const auto l = pt.spectrum.eigenvalues[k];
    if (std::abs(l.imag()) < 1e-9 * radius) zero = std::min(zero, std::abs(l.real()));
    else pair = std::min(pair, std::abs(l.real()));
  }
  EXPECT_LE(zero, 1e-8 * radius);
  EXPECT_LE(pair, 1e-8 * radius);
  IsolatedNetwork q = m;
  q.set_parameter("w0", pt.q);
  q.set_parameter("z0", pt.p + 2.0);
  const auto e = newton_equilibrium(q, pt.x, {});
  ASSERT_TRUE(e.converged);
  const auto one = continue_equilibrium(q, e.x, towards("z0", pt.p - 2.0));
  EXPECT_NEAR(first_of(one, "H").point.p, pt.p, 1e-6);
  q.set_parameter("z0", pt.p);
  Vec f(q.dim());
  q.rhs(0.0, pt.x, f);
  EXPECT_LE(f.lpNorm<Eigen::Infinity>(), 1e-9);
  Mat J(q.dim(), q.dim());
  q.jacobian(0.0, pt.x, J);
  const auto sp = analyse_spectrum(J);
  double zero_newton = INFINITY;
  for (Eigen::Index k = 0; k < sp.eigenvalues.size(); ++k)
    if (std::abs(sp.eigenvalues[k].imag()) < 1e-9 * radius)
      zero_newton = std::min(zero_newton, std::abs(sp.eigenvalues[k].real()));
  EXPECT_LE(zero_newton, 1e-7);
}

// The third fold of the branch down from the least unstable equilibrium
// lies on states with x1 = x3; followed in w0 it meets, at w0 = 200 where
// -Γ + w0 a / 4 = 0 at x1 = x3 = 0, a second zero eigenvalue that breaks the
// x1 = x3 symmetry. The kernel there is two-dimensional (no Jordan block):
// not a Bogdanov-Takens point, and the curve says so in a note.
TEST(Curve, NetworkFoldMeetingABranchPointIsNotBogdanovTakens) {
  IsolatedNetwork m = c1_network();
  const auto br = continue_equilibrium(m, least_unstable(m), towards("z0", 0.0));
  std::vector<const SpecialPoint*> lps;
  for (const auto& s : br.special)
    if (s.type == "LP") lps.push_back(&s);
  ASSERT_GE(lps.size(), 3u) << br.status;
  EXPECT_NEAR(lps[2]->point.p, 324.5021, 1e-3);
  const auto cv = continue_curve(m, *lps[2], curve_options("LP", "z0", "w0", 300.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  EXPECT_TRUE(of_type(cv, "BT").empty());
  int kernel_notes = 0;
  for (const auto& n : cv.notes)
    if (n.find("two-dimensional kernel") != std::string::npos) ++kernel_notes;
  EXPECT_EQ(kernel_notes, 1);
}
