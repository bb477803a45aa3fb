// Curves of folds (LPC), period doublings (PD) and Neimark-Sacker points (NS)
// of cycles by shooting, on the C1 rotating wave and its period-doubled branch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>
#include <iomanip>
#include <iostream>

#include "cycle_support.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/core/error.hpp"

namespace stsp::test {
namespace {

// Every column of the analytic Jacobian a against the differences f.
void expect_columns_agree(const CycleCurveSystem& a, const CycleCurveSystem& f) {
  ASSERT_EQ(a.J.cols(), f.J.cols());
  for (Eigen::Index i = 0; i < a.J.cols(); ++i)
    EXPECT_LT((a.J.col(i) - f.J.col(i)).cwiseAbs().maxCoeff(),
              1e-5 * (1.0 + f.J.col(i).cwiseAbs().maxCoeff()))
        << "column " << i;
}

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
  expect_columns_agree(a, f);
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
  expect_columns_agree(a, f);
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
    // From the periodic QR the pair's mean stays within 3e-9 of 1 (the
    // eigenvalues of the formed monodromy strayed by up to ~1e-5 near
    // w0 = 206.5).
    EXPECT_LT(pt.trivial_distance, 1e-8) << pt.q;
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

inline const CycleCurvePoint* point_of_type(const CycleCurve& cv, const std::string& type) {
  for (const auto& pt : cv.points)
    if (pt.type == type) return &pt;
  return nullptr;
}

// The fold-flip (LPPD) where the LPC and the second PD of the z0 branch
// below C1 (z0 = 188.21 and 188.72 at w0 = 190) meet as w0 falls: located
// on the LPC curve (a multiplier through -1) and on the PD curve (a second
// multiplier through +1), the same point from both; and the one-parameter
// z0 branch at that w0 has its fold there with a multiplier at -1.
TEST(CycleCurve, FoldFlipOnTheLpcAndThePdCurveAgreeWithTheZ0BranchThere) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 150.0);
  const auto lpc = of_type(br, "LPC"), pd = of_type(br, "PD");
  ASSERT_EQ(lpc.size(), 1u) << br.status;
  ASSERT_EQ(pd.size(), 2u) << br.status;
  CurveOptions o = lpc_options(185.0);
  const auto lc = continue_cycle_curve(m, *lpc[0], o);
  o.type = "PD";
  const auto pc = continue_cycle_curve(m, *pd[1], o);
  ASSERT_TRUE(lc.completed) << lc.status;
  ASSERT_TRUE(pc.completed) << pc.status;
  const auto* a = point_of_type(lc, "LPPD");
  const auto* b = point_of_type(pc, "LPPD");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  for (const auto* x : {a, b}) {
    EXPECT_LE(std::abs(x->check), x->check_tolerance);
    EXPECT_LT(std::abs(x->check), 1e-9);
    EXPECT_LT(x->residual, 1e-8);
    EXPECT_LE(x->critical_distance, x->tolerance);
  }
  EXPECT_EQ(a->check_name, "mu + 1");
  EXPECT_EQ(b->check_name, "mu - 1");
  std::cout << std::setprecision(12) << "LPPD on the LPC curve: (w0, z0) = (" << a->q << ", "
            << a->p << "), on the PD curve: (" << b->q << ", " << b->p << "); differences "
            << a->q - b->q << ", " << a->p - b->p << "\n";
  EXPECT_NEAR(a->q, b->q, 1e-6);
  EXPECT_NEAR(a->p, b->p, 1e-6);
  EXPECT_NEAR(a->period, b->period, 1e-6);
  // No other codimension-two point on either piece, and the fold-flip once.
  for (const auto* cv : {&lc, &pc}) {
    int lppd = 0;
    for (const auto& pt : cv->points) {
      EXPECT_TRUE(pt.type.empty() || pt.type == "EP" || pt.type == "LPPD") << pt.type;
      lppd += pt.type == "LPPD";
    }
    EXPECT_EQ(lppd, 1);
  }

  IsolatedNetwork mq(preset("C1"));
  mq.set_parameter("w0", a->q);
  const auto bq = c1_branch(mq, "z0", 150.0);
  const auto lq = of_type(bq, "LPC"), pq = of_type(bq, "PD");
  ASSERT_FALSE(lq.empty()) << bq.status;
  double nearest = INFINITY;  // the fold's multiplier nearest -1
  for (Eigen::Index k = 0; k < lq[0]->point.floquet.multipliers.size(); ++k)
    nearest = std::min(nearest, std::abs(lq[0]->point.floquet.multipliers[k] + 1.0));
  std::cout << "z0 branch at that w0: LPC at z0 = " << lq[0]->point.p << " (" << lq[0]->point.p - a->p
            << " from the curve's, |mu + 1| = " << nearest << ")";
  for (const auto* s : pq) std::cout << ", PD at z0 = " << s->point.p;
  std::cout << "\n";
  EXPECT_NEAR(lq[0]->point.p, a->p, 1e-6);
  EXPECT_LT(nearest, 1e-5);
}

// The same PD curve past the fold-flip: it turns in w0 near 182.86 and a
// second multiplier passes through -1 (R2, 1:2 resonance) before the curve
// turns up through the z0 branch's first period doubling. The one-parameter
// z0 branch at the R2's w0 passes through it, with both multipliers at -1
// at once (their mean, which a Jordan block keeps accurate).
TEST(CycleCurve, PdCurveMeetsAStrongResonanceSeenOnTheZ0BranchThere) {
  IsolatedNetwork m(preset("C1"));
  const auto br = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(br, "PD");
  ASSERT_EQ(pd.size(), 2u) << br.status;
  CurveOptions o = lpc_options(170.0);  // not reached: the curve turns back up
  o.type = "PD";
  o.max_points = 30;
  const auto pc = continue_cycle_curve(m, *pd[1], o);
  ASSERT_FALSE(pc.failed) << pc.status;
  const auto* r2 = point_of_type(pc, "R2");
  ASSERT_NE(r2, nullptr);
  EXPECT_EQ(r2->check_name, "mu + 1");
  EXPECT_LE(std::abs(r2->check), r2->check_tolerance);
  EXPECT_LT(std::abs(r2->check), 1e-9);
  EXPECT_LE(r2->critical_distance, r2->tolerance);

  IsolatedNetwork mq(preset("C1"));
  mq.set_parameter("w0", r2->q);
  const auto bq = c1_branch(mq, "z0", 150.0);
  // The branch passes through the R2 itself, so its special point there
  // (whatever the label: the pair at -1 reads as PD or NS) is the one nearest.
  const CycleSpecialPoint* near = nullptr;
  for (const auto& s : bq.special)
    if (!near || std::abs(s.point.p - r2->p) < std::abs(near->point.p - r2->p)) near = &s;
  // The two multipliers nearest -1.
  const auto& mu = near->point.floquet.multipliers;
  std::vector<std::complex<double>> v(mu.data(), mu.data() + mu.size());
  std::sort(v.begin(), v.end(), [](auto x, auto y) { return std::abs(x + 1.0) < std::abs(y + 1.0); });
  const double mean = std::abs(0.5 * (v[0] + v[1]) + 1.0);
  std::cout << std::setprecision(12) << "R2 on the PD curve: (w0, z0) = (" << r2->q << ", " << r2->p
            << "); z0 branch there: " << near->type << " at z0 = " << near->point.p
            << ", multipliers " << v[0]
            << ", " << v[1] << " (" << near->point.p - r2->p << " from the curve's)\n";
  EXPECT_NEAR(near->point.p, r2->p, 1e-6);
  EXPECT_LT(mean, 1e-6);
}

// The period-doubled branch switched at the first PD of the z0 branch from
// C1 at the model's w0: it carries a Neimark-Sacker point (z0 = 194.232 at
// w0 = 190), where none of the primary branches has one.
inline CycleBranch doubled_branch(const Model& m) {
  const auto br = c1_branch(m, "z0", 150.0);
  const auto pd = of_type(br, "PD");
  EXPECT_FALSE(pd.empty()) << br.status;
  if (pd.empty()) return {};
  return continue_cycle_from_special(m, *pd[0], c1_options("z0", 150.0));
}

// The NS system's four G rows (the curve uses two) against differences of
// the whole map, off the curve in κ and with a phase reference off the
// point, so that no column is zero by construction.
TEST(CycleCurve, NsJacobianAgreesWithDifferencesOfTheWholeSystem) {
  IsolatedNetwork m(preset("C1"));
  const auto db = doubled_branch(m);
  const auto ns = of_type(db, "NS");
  ASSERT_EQ(ns.size(), 1u) << db.status;
  const auto* sp = ns[0];
  const int n = m.dim();
  Vec u(n + 4);
  u << sp->point.x0, sp->point.period, sp->point.p, m.parameter("w0"),
      std::cos(std::arg(sp->critical)) + 0.05;
  const Vec x_ref = sp->point.x0 + 1e-3 * Vec::Ones(n);
  Mat b(n, 2), c(n, 2);
  b.col(0) = Vec::LinSpaced(n, 1.0, 2.0).normalized();
  b.col(1) = Vec::LinSpaced(n, -1.0, 1.0).normalized();
  c.col(0) = Vec::Ones(n) / std::sqrt(n * 1.0);
  c.col(1) = Vec::LinSpaced(n, 0.0, 1.0).normalized();
  const auto io = CycleContinuationOptions::default_integrator();
  const auto a = cycle_curve_system(m, "NS", "z0", "w0", u, x_ref, b, c, io, false);
  const auto f = cycle_curve_system(m, "NS", "z0", "w0", u, x_ref, b, c, io, true);
  ASSERT_EQ(a.J.rows(), n + 5);
  ASSERT_EQ(a.J.cols(), n + 4);
  EXPECT_LT((a.F - f.F).cwiseAbs().maxCoeff(), 1e-15);
  expect_columns_agree(a, f);
}

// The NS curve from the doubled branch's NS at w0 = 190, in w0: at
// w0 = 190.5 it passes through the NS that the doubled branch at w0 = 190.5
// locates from its multipliers; the pair's angle grows to pi, where the
// curve meets a 1:2 resonance (both multipliers at -1, checked on the
// periodic QR's multipliers) and goes on as neutral saddles (real mu, 1/mu).
// The PD curve of the same doubled cycle meets the same R2.
TEST(CycleCurve, NsCurveInW0PassesThroughTheDoubledBranchNsAtW0Of1905AndMeetsItsPdCurveAtR2) {
  IsolatedNetwork m(preset("C1"));
  const auto db = doubled_branch(m);
  const auto ns = of_type(db, "NS");
  ASSERT_EQ(ns.size(), 1u) << db.status;
  EXPECT_NEAR(ns[0]->point.p, 194.2324386, 1e-6);
  CurveOptions o = lpc_options(191.0);
  o.type = "NS";
  o.at = {190.5};
  const auto cv = continue_cycle_curve(m, *ns[0], o);
  ASSERT_TRUE(cv.completed) << cv.status;
  const auto* uz = point_of_type(cv, "UZ");
  const auto* r2 = point_of_type(cv, "R2");
  ASSERT_NE(uz, nullptr);
  ASSERT_NE(r2, nullptr);
  for (const auto& pt : cv.points) {
    EXPECT_LE(pt.residual, 1e-9) << "at w0 = " << pt.q;
    EXPECT_LE(pt.critical_distance, pt.tolerance) << "at w0 = " << pt.q << ", kappa " << pt.kappa;
    // The curve meets R2 once: NS points before it, neutral saddles after.
    if (pt.type != "R2") {
      EXPECT_EQ(std::abs(pt.kappa) > 1, pt.q > r2->q) << "at w0 = " << pt.q;
    }
  }

  IsolatedNetwork m2(preset("C1"));
  m2.set_parameter("w0", 190.5);
  const auto db2 = doubled_branch(m2);
  const auto ns2 = of_type(db2, "NS");
  ASSERT_EQ(ns2.size(), 1u) << db2.status;
  std::cout << std::setprecision(12) << "NS curve at w0 = 190.5: z0 = " << uz->p << ", T = "
            << uz->period << ", kappa = " << uz->kappa << "; doubled branch's NS: z0 = "
            << ns2[0]->point.p << ", T = " << ns2[0]->point.period
            << ", cos arg = " << std::cos(std::arg(ns2[0]->critical)) << "\n";
  EXPECT_NEAR(uz->p, ns2[0]->point.p, 1e-7);
  EXPECT_NEAR(uz->period, ns2[0]->point.period, 1e-7);
  EXPECT_NEAR(uz->kappa, std::cos(std::arg(ns2[0]->critical)), 1e-7);

  EXPECT_EQ(r2->check_name, "mu + 1");
  EXPECT_LE(std::abs(r2->check), r2->check_tolerance);
  EXPECT_NEAR(r2->kappa, -1.0, 1e-9);
  std::vector<std::complex<double>> v(r2->multipliers.data(),
                                      r2->multipliers.data() + r2->multipliers.size());
  std::sort(v.begin(), v.end(), [](auto x, auto y) { return std::abs(x + 1.0) < std::abs(y + 1.0); });
  std::cout << "R2 on the NS curve: (w0, z0) = (" << r2->q << ", " << r2->p << "), multipliers "
            << v[0] << ", " << v[1] << "\n";
  EXPECT_LT(std::abs(0.5 * (v[0] + v[1]) + 1.0), 1e-9);
  EXPECT_LT(std::abs(v[0] + 1.0), r2->tolerance);
  EXPECT_LT(std::abs(v[1] + 1.0), r2->tolerance);

  // A second method: the R2 is where the doubled cycle's PD curve meets the
  // NS curve. The doubled branch at w0 = 192 has no NS; the PD below its
  // fold is followed down in w0 and passes through the same R2.
  IsolatedNetwork m3(preset("C1"));
  m3.set_parameter("w0", 192.0);
  const auto db3 = doubled_branch(m3);
  const auto pd3 = of_type(db3, "PD");
  ASSERT_FALSE(pd3.empty()) << db3.status;
  CurveOptions o3 = lpc_options(190.5);
  o3.type = "PD";
  o3.max_points = 20;  // the R2 is the 19th row; past it the curve turns back up in w0
  const auto pc = continue_cycle_curve(m3, *pd3[0], o3);
  ASSERT_FALSE(pc.failed) << pc.status;
  const auto* r2pd = point_of_type(pc, "R2");
  ASSERT_NE(r2pd, nullptr) << pc.status;
  std::cout << "R2 on the doubled cycle's PD curve: (w0, z0) = (" << r2pd->q << ", " << r2pd->p
            << ")\n";
  EXPECT_NEAR(r2pd->q, r2->q, 1e-8);
  EXPECT_NEAR(r2pd->p, r2->p, 1e-8);
  EXPECT_NEAR(r2pd->period, r2->period, 1e-8);
}

TEST(CycleCurve, StartOfTheWrongTypeIsRefused) {
  IsolatedNetwork m(preset("C1"));
  CycleSpecialPoint sp;
  sp.type = "PD";
  EXPECT_THROW(continue_cycle_curve(m, sp, lpc_options(300.0)), InputError);
}

}  // namespace
}  // namespace stsp::test
