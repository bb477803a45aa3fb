// The LPC curve in w0 from C1 to w0 = 300, through the z0 branch's fold at
// w0 = 250 on the way (a UZ point; the default test ends there).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "cycle_support.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/core/error.hpp"

namespace stsp::test {
namespace {

TEST(CycleCurve, LpcCurveInW0To300PassesThroughTheZ0BranchFoldAtW0Of250) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 1500.0);
  const auto* sp = first_lpc(br);
  ASSERT_NE(sp, nullptr) << br.status;
  EXPECT_NEAR(sp->point.p, 734.683, 1e-2);

  CurveOptions o = lpc_options(300.0);
  o.at = {250.0};
  const auto cv = continue_cycle_curve(m, *sp, o);
  ASSERT_TRUE(cv.completed) << cv.status;
  const CycleCurvePoint* uz = nullptr;
  for (const auto& pt : cv.points) {
    EXPECT_LT(pt.residual, 1e-8) << pt.q;
    EXPECT_LE(pt.critical_distance, pt.tolerance) << pt.q;
    EXPECT_LT(pt.trivial_distance, 1e-8) << pt.q;  // as in the default test (3.1e-9 measured)
    if (pt.type == "UZ") uz = &pt;
  }
  EXPECT_EQ(cv.points.back().q, 300.0);
  ASSERT_NE(uz, nullptr);
  EXPECT_NEAR(uz->q, 250.0, 1e-10);
  // The second method: the one-parameter z0 branch at w0 = 250, whose LPC
  // the collocation locates from its own fold condition.
  IsolatedNetwork m250(preset("C1"));
  m250.set_parameter("w0", 250.0);
  const auto br250 = c1_branch(m250, "z0", 3000.0);
  const auto* sp250 = first_lpc(br250);
  ASSERT_NE(sp250, nullptr) << br250.status << " curve at z0 = " << uz->p;
  std::cout << std::setprecision(12) << "curve at w0 = 250: z0 = " << uz->p << ", T = " << uz->period
            << "; z0 branch LPC: z0 = " << sp250->point.p << ", T = " << sp250->point.period
            << "; " << cv.points.size() << " curve points, z0 = " << cv.points.back().p
            << " at w0 = 300\n";
  EXPECT_NEAR(uz->p, sp250->point.p, 1e-6 * sp250->point.p);
  EXPECT_NEAR(uz->period, sp250->point.period, 1e-6 * sp250->point.period);
}

}  // namespace
}  // namespace stsp::test
