// The variational flow on both carriers (CVODES; Dopri5 and RKF78): tangent and parameter columns
// against finite differences of the flow, the divergence integral against
// Lorenz's constant trace, monodromy factors against their product, and the
// error-control choice.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "stsp/core/error.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"

using namespace stsp;

namespace {

IntegratorOptions opts(Method m, double rtol = 1e-11, double atol = 1e-13) {
  IntegratorOptions o;
  o.method = m;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

std::unique_ptr<Model> preset_model(const std::string& name) {
  return make_model("stsp", select_presets(load_presets(), name).at(0).apply());
}

const Method kCarriers[] = {Method::Bdf, Method::Adams, Method::Dopri5, Method::Rkf78};

// x(T) from x0 under the state alone, tighter than the flow under test.
Vec end_state(const Model& m, const Vec& x0, double T, Method meth) {
  VariationalFlow f(m, VariationalFlowOptions(opts(meth, 1e-12, 1e-14)));
  f.reset(0.0, x0, Mat());
  f.advance(T);
  return f.state();
}

}  // namespace

TEST(VariationalFlow, TangentsAndParameterColumnMatchFiniteDifferences) {
  const auto m = preset_model("chaos-U4");
  const Vec x0 = m->default_initial_state();
  const int n = m->dim();
  const double T = 2.0;
  const std::pair<ErrorControl, double> controls[] = {
      {ErrorControl::State, 1.0},
      {ErrorControl::StateAndTangents, 1.0},
      {ErrorControl::StateAndTangents, 100.0},
      {ErrorControl::StateAndTangentColumns, 100.0}};
  for (Method meth : kCarriers) {
    for (auto [ec, factor] : controls) {
      SCOPED_TRACE(method_name(meth) + " " + error_control_name(ec) + " " + std::to_string(factor));
      VariationalFlowOptions o(opts(meth), ec);
      o.tangent_tolerance = factor;
      o.parameter = "z0";
      VariationalFlow flow(*m, o);
      flow.reset(0.0, x0, Mat::Identity(n, n), true);
      flow.advance(T);
      ASSERT_EQ(flow.tangents().cols(), n);
      ASSERT_EQ(flow.parameter_column().size(), n);
      EXPECT_LT((flow.state() - end_state(*m, x0, T, meth)).norm(), 1e-7 * flow.state().norm());
      for (int j = 0; j < n; ++j) {
        // h balances truncation (h^2) against the flow's round-off (~1e-11 / h).
        const double h = 1e-4;
        Vec xp = x0, xm = x0;
        xp[j] += h;
        xm[j] -= h;
        const Vec fd = (end_state(*m, xp, T, meth) - end_state(*m, xm, T, meth)) / (2 * h);
        EXPECT_LT((flow.tangents().col(j) - fd).norm(), 5e-5 * std::max(1.0, fd.norm()))
            << "column " << j;
      }
      auto mp = m->clone(), mm = m->clone();
      const double z0 = m->parameter("z0"), h = 1e-4 * z0;
      mp->set_parameter("z0", z0 + h);
      mm->set_parameter("z0", z0 - h);
      const Vec fd = (end_state(*mp, x0, T, meth) - end_state(*mm, x0, T, meth)) / (2 * h);
      EXPECT_LT((flow.parameter_column() - fd).norm(), 5e-5 * std::max(1.0, fd.norm()));
    }
  }
}

TEST(VariationalFlow, DivergenceIntegralOfLorenzIsExact) {
  Lorenz m;
  const double trace = -(10.0 + 1.0 + 8.0 / 3.0);
  for (Method meth : kCarriers) {
    SCOPED_TRACE(method_name(meth));
    VariationalFlowOptions o(opts(meth, 1e-9, 1e-11));
    o.divergence = true;
    VariationalFlow flow(m, o);
    for (int k : {0, 2}) {
      flow.reset(1.0, m.default_initial_state(), Mat::Identity(3, k));
      flow.advance(1.5);
      EXPECT_NEAR(flow.divergence_integral(), 0.5 * trace, 1e-9) << k << " tangents";
      // A second advance continues the integral; a reset starts it again.
      flow.advance(3.0);
      EXPECT_NEAR(flow.divergence_integral(), 2.0 * trace, 1e-9) << k << " tangents";
      EXPECT_DOUBLE_EQ(flow.time(), 3.0);
    }
  }
}

TEST(VariationalFlow, FactorsMultiplyToTheTangents) {
  const auto m = preset_model("C1");
  const int n = m->dim();
  const Vec x0 = end_state(*m, m->default_initial_state(), 50.0, Method::Dopri5);
  for (Method meth : kCarriers) {
    SCOPED_TRACE(method_name(meth));
    VariationalFlow flow(*m, VariationalFlowOptions(opts(meth, 1e-10, 1e-12)));
    flow.reset(0.0, x0, Mat::Identity(n, n));
    flow.advance(4.0);
    const Mat whole = flow.tangents();
    std::vector<Mat> factors;
    flow.reset(0.0, x0, Mat::Identity(n, n));
    flow.advance(4.0, &factors);
    // The Runge-Kutta carriers cut a factor every 16 steps, CVODES at
    // 16 equal times.
    if (is_cvode(meth)) EXPECT_EQ(factors.size(), 16u);
    else EXPECT_GT(factors.size(), 4u);
    EXPECT_LT((monodromy_from_segments(factors) - flow.tangents()).norm(),
              1e-13 * flow.tangents().norm());
    // Cutting factors changes the steps (CVODES restarts), not the product.
    EXPECT_LT((flow.tangents() - whole).norm(), 1e-6 * whole.norm());
    for (const Mat& F : factors) EXPECT_EQ(F.rows(), n);
  }
}

// Controlling the tangents' error costs steps: the tangent columns carry
// the directions the state, on its attractor, no longer shows, the
// stiffest of them contracting at ~30/s; a looser tolerance on them costs
// fewer.
TEST(VariationalFlow, ErrorControlOnTheTangentsTakesMoreSteps) {
  const auto m = preset_model("C1");
  const int n = m->dim();
  const Vec x0 = end_state(*m, m->default_initial_state(), 50.0, Method::Dopri5);
  auto steps = [&](ErrorControl ec, double factor) {
    VariationalFlowOptions o(opts(Method::Dopri5, 1e-8, 1e-10), ec);
    o.tangent_tolerance = factor;
    VariationalFlow flow(*m, o);
    flow.reset(0.0, x0, Mat::Identity(n, n));
    flow.advance(10.0);
    return flow.stats().steps;
  };
  const long state = steps(ErrorControl::State, 1.0);
  const long loose = steps(ErrorControl::StateAndTangents, 100.0);
  const long strict = steps(ErrorControl::StateAndTangents, 1.0);
  EXPECT_GT(loose, state);
  EXPECT_GT(strict, loose);
  // Measured against its column's size, an entry near zero no longer holds
  // the step to the absolute tolerance: fewer steps at the same factor, more
  // than the state alone.
  const long columns = steps(ErrorControl::StateAndTangentColumns, 100.0);
  EXPECT_LT(columns, loose);
  EXPECT_GT(columns, state);
}

TEST(VariationalFlow, RejectsBadInput) {
  Lorenz m;
  const Vec x0 = m.default_initial_state();
  EXPECT_THROW(VariationalFlow(m, VariationalFlowOptions(opts(Method::Rosenbrock4))), InputError);
  VariationalFlowOptions unknown(opts(Method::Dopri5));
  unknown.parameter = "nope";
  EXPECT_THROW(VariationalFlow(m, unknown), InputError);
  VariationalFlowOptions step(opts(Method::Dopri5));
  step.first_step = -1;
  EXPECT_THROW(VariationalFlow(m, step), InputError);
  VariationalFlowOptions tight(opts(Method::Dopri5), ErrorControl::StateAndTangents);
  tight.tangent_tolerance = 0.5;
  EXPECT_THROW(VariationalFlow(m, tight), InputError);
  EXPECT_EQ(parse_error_control("state+tangents"), ErrorControl::StateAndTangents);
  EXPECT_EQ(parse_error_control("state+columns"), ErrorControl::StateAndTangentColumns);
  EXPECT_THROW(parse_error_control("tangents"), InputError);
  for (Method meth : kCarriers) {
    SCOPED_TRACE(method_name(meth));
    VariationalFlow flow(m, VariationalFlowOptions(opts(meth)));
    EXPECT_THROW(flow.advance(1.0), InputError);                       // before reset
    EXPECT_THROW(flow.reset(0.0, x0, Mat::Identity(3, 3), true), InputError);  // no parameter
    EXPECT_THROW(flow.reset(0.0, x0, Mat::Identity(2, 2)), InputError);
    EXPECT_THROW(flow.reset(0.0, Vec::Zero(2), Mat()), InputError);
    flow.reset(0.0, x0, Mat::Identity(3, 2));
    std::vector<Mat> factors;
    EXPECT_THROW(flow.advance(1.0, &factors), InputError);  // factors need 3 columns
    EXPECT_THROW(flow.advance(0.0), NumericalError);         // not later than time()
    IntegratorOptions few = opts(meth);
    few.max_steps = 5;
    VariationalFlow short_of_steps(m, VariationalFlowOptions(few));
    short_of_steps.reset(0.0, x0, Mat::Identity(3, 3));
    EXPECT_THROW(short_of_steps.advance(50.0), NumericalError);
  }
}
