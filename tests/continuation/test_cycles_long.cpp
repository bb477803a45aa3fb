// The two long cycle branches of the C1 rotating wave, followed to their
// ends (label "long": each takes seconds).
#include <gtest/gtest.h>

#include <cmath>

#include "cycle_support.hpp"

using namespace stsp;
using namespace stsp::test;

TEST(CycleBranchEnds, C1UpBranchPassesItsFoldAndEndsAtPeriod20) {
  // Up in z0 the rotating wave turns back in a fold of cycles and returns
  // along the unstable sheet, its period growing without bound towards a
  // heteroclinic cycle; --max-period 20 ends it.
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 1500.0, 20.0);
  ASSERT_TRUE(br.completed) << br.status;
  const auto lpc = of_type(br, "LPC");
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  EXPECT_EQ(br.special.size(), 1u);
  EXPECT_NEAR(lpc[0]->point.p, fold_by_shooting(m, "z0", *lpc[0]), 1e-7);
  EXPECT_NEAR(lpc[0]->point.p, 734.683, 1e-3);
  const auto& end = br.points.back();
  EXPECT_EQ(end.period, 20.0);
  EXPECT_NEAR(end.p, 631.0, 0.1);
  // The end by multiple shooting (its largest multiplier is ~1e125).
  EXPECT_NEAR(end.p, p_at_period_multi(m, "z0", 20.0, br.last, end.p, 80), 1e-7);
  bool before = true;
  for (const auto& pt : br.points) {
    if (pt.type == "LPC") {
      before = false;
      continue;
    }
    EXPECT_EQ(pt.outside, before ? 0 : 1) << "z0 = " << pt.p;
  }
  EXPECT_FALSE(before);
}

TEST(CycleBranchEnds, C1W0BranchPassesItsFoldNear29_95) {
  // Down in w0 the rotating wave folds near w0 = 29.95 and returns on an
  // unstable sheet (multipliers to 1e20 and beyond) that period-doubles
  // before it, too, approaches a heteroclinic cycle.
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "w0", 0.0, 12.0);
  ASSERT_TRUE(br.completed) << br.status;
  const auto lpc = of_type(br, "LPC");
  const auto pd = of_type(br, "PD");
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  ASSERT_EQ(pd.size(), 1u) << br.status;
  EXPECT_NEAR(lpc[0]->point.p, 29.95, 0.01);
  EXPECT_NEAR(lpc[0]->point.p, fold_by_shooting(m, "w0", *lpc[0]), 1e-7);
  EXPECT_GT(std::abs(pd[0]->point.floquet.multipliers[0]), 1e15);
  EXPECT_NEAR(pd[0]->point.p, pd_by_multiple_shooting(m, "w0", *pd[0], 40), 1e-7);
  EXPECT_EQ(br.points.back().period, 12.0);
}
