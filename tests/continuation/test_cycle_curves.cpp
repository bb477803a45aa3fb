// Curves of folds of cycles (LPC) by shooting, on the C1 rotating wave.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(CycleCurve, StartOfTheWrongTypeIsRefused) {
  IsolatedNetwork m(preset("C1"));
  CycleSpecialPoint sp;
  sp.type = "PD";
  EXPECT_THROW(continue_cycle_curve(m, sp, lpc_options(300.0)), InputError);
}

}  // namespace
}  // namespace stsp::test
