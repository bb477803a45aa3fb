// Curves of folds of cycles (LPC) by shooting, on the C1 rotating wave.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "cycle_support.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/core/error.hpp"

namespace stsp::test {
namespace {

TEST(CycleCurve, JacobianBlocksAgreeWithDifferencesOfTheWholeSystem) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 1500.0);
  const auto* sp = first_lpc(br);
  ASSERT_NE(sp, nullptr) << br.status;
  const int n = m.dim();
  Vec u(n + 3);
  u << sp->point.x0, sp->point.period, sp->point.p, m.parameter("w0");
  const Vec b = Vec::Ones(n + 1) / std::sqrt(n + 1.0), c = b;
  const auto io = CycleContinuationOptions::default_integrator();
  const auto a = cycle_curve_system(m, "LPC", "z0", "w0", u, sp->point.x0, b, c, io, false);
  const auto f = cycle_curve_system(m, "LPC", "z0", "w0", u, sp->point.x0, b, c, io, true);
  ASSERT_EQ(a.J.rows(), n + 2);
  EXPECT_LT((a.F - f.F).cwiseAbs().maxCoeff(), 1e-15);
  for (int i = 0; i < n + 3; ++i)
    EXPECT_LT((a.J.col(i) - f.J.col(i)).cwiseAbs().maxCoeff(),
              1e-5 * (1.0 + f.J.col(i).cwiseAbs().maxCoeff()))
        << "column " << i;
}

// The same for the PD system, at the z0 branch's first period doubling.
TEST(CycleCurve, PdJacobianAgreesWithDifferencesOfTheWholeSystem) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(br, "PD");
  ASSERT_FALSE(pd.empty()) << br.status;
  const auto* sp = pd[0];
  const int n = m.dim();
  Vec u(n + 3);
  u << sp->point.x0, sp->point.period, sp->point.p, m.parameter("w0");
  // A phase reference off the point, so that the phase row's parameter
  // columns are not zero.
  const Vec x_ref = sp->point.x0 + 1e-3 * Vec::Ones(n);
  const Vec b = Vec::LinSpaced(n, 1.0, 2.0).normalized(), c = Vec::Ones(n) / std::sqrt(n * 1.0);
  const auto io = CycleContinuationOptions::default_integrator();
  const auto a = cycle_curve_system(m, "PD", "z0", "w0", u, x_ref, b, c, io, false);
  const auto f = cycle_curve_system(m, "PD", "z0", "w0", u, x_ref, b, c, io, true);
  ASSERT_EQ(a.J.rows(), n + 2);
  for (int i = 0; i < n + 3; ++i)
    EXPECT_LT((a.J.col(i) - f.J.col(i)).cwiseAbs().maxCoeff(),
              1e-5 * (1.0 + f.J.col(i).cwiseAbs().maxCoeff()))
        << "column " << i;
}

// The PD curve from the z0 branch's first period doubling (w0 = 190), in w0:
// at w0 = 200 it passes through the period doubling that the one-parameter
// z0 branch at w0 = 200 locates from its multipliers, and the condition (a
// multiplier at -1) holds at every point within the bound printed with it.
TEST(CycleCurve, PdCurveInW0PassesThroughTheZ0BranchPeriodDoublingAtW0Of200) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(br, "PD");
  ASSERT_FALSE(pd.empty()) << br.status;
  EXPECT_NEAR(pd[0]->point.p, 196.945967, 1e-5);
  CurveOptions o = lpc_options(205.0);
  o.type = "PD";
  o.at = {200.0};
  const auto cv = continue_cycle_curve(m, *pd[0], o);
  ASSERT_TRUE(cv.completed) << cv.status;
  const CycleCurvePoint* uz = nullptr;
  for (const auto& pt : cv.points) {
    EXPECT_LT(pt.residual, 1e-8) << pt.q;
    EXPECT_LE(pt.critical_distance, pt.tolerance) << pt.q;
    EXPECT_LT(pt.tolerance, 1e-5) << pt.q;
    if (pt.type == "UZ") uz = &pt;
  }
  ASSERT_NE(uz, nullptr);
  EXPECT_NEAR(uz->q, 200.0, 1e-10);
  IsolatedNetwork m200(preset("C1"));
  m200.set_parameter("w0", 200.0);
  const auto br200 = c1_branch(m200, "z0", 150.0);
  const auto pd200 = of_type(br200, "PD");
  ASSERT_FALSE(pd200.empty()) << br200.status;
  std::cout << std::setprecision(12) << "PD curve at w0 = 200: z0 = " << uz->p
            << ", T = " << uz->period << "; z0 branch PD: z0 = " << pd200[0]->point.p
            << ", T = " << pd200[0]->point.period << "; " << cv.points.size() << " points\n";
  EXPECT_NEAR(uz->p, pd200[0]->point.p, 1e-7);
  EXPECT_NEAR(uz->period, pd200[0]->point.period, 1e-6);
}

// The LPC curve from the z0 branch's fold at w0 = 190, in w0 to 250: it
// ends on the fold that the one-parameter z0 branch at w0 = 250 locates from
// its own fold condition. Both branches stop soon after their folds (the
// period limit), where the period grows towards the heteroclinic loop.
TEST(CycleCurve, LpcCurveInW0EndsOnTheZ0BranchFoldAtW0Of250) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 1500.0, 7.0);
  const auto* sp = first_lpc(br);
  ASSERT_NE(sp, nullptr) << br.status;
  EXPECT_NEAR(sp->point.p, 734.683, 1e-2);
  const auto cv = continue_cycle_curve(m, *sp, lpc_options(250.0));
  ASSERT_TRUE(cv.completed) << cv.status;
  for (const auto& pt : cv.points) {
    EXPECT_LT(pt.residual, 1e-8) << pt.q;
    EXPECT_LE(pt.critical_distance, pt.tolerance) << pt.q;
    // The eigenvalues of the formed monodromy: the pair's mean strays from
    // 1 by up to ~1e-5 near w0 = 206.5 (the tolerance grows with it).
    EXPECT_LT(pt.trivial_distance, 1e-4) << pt.q;
  }
  const auto& end = cv.points.back();
  ASSERT_EQ(end.type, "EP");
  EXPECT_EQ(end.q, 250.0);
  IsolatedNetwork m250(preset("C1"));
  m250.set_parameter("w0", 250.0);
  const auto br250 = c1_branch(m250, "z0", 3000.0, 8.0);
  const auto* sp250 = first_lpc(br250);
  ASSERT_NE(sp250, nullptr) << br250.status << " curve at z0 = " << end.p;
  std::cout << std::setprecision(12) << "LPC curve at w0 = 250: z0 = " << end.p
            << ", T = " << end.period << "; z0 branch LPC: z0 = " << sp250->point.p
            << ", T = " << sp250->point.period << "; " << cv.points.size() << " curve points\n";
  EXPECT_NEAR(end.p, sp250->point.p, 1e-6 * sp250->point.p);
  EXPECT_NEAR(end.period, sp250->point.period, 1e-6 * sp250->point.period);
}

TEST(CycleCurve, StartOfTheWrongTypeIsRefused) {
  IsolatedNetwork m(preset("C1"));
  CycleSpecialPoint sp;
  sp.type = "PD";
  EXPECT_THROW(continue_cycle_curve(m, sp, lpc_options(300.0)), InputError);
}

}  // namespace
}  // namespace stsp::test
