#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "stsp/integrate/cvode_integrator.hpp"
#include "stsp/core/error.hpp"
#include "stsp/integrate/integrator.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"
#include "stsp/model/stsp_network.hpp"
// Private to the library: the sparse RKF78 against odeint's.
#include "odeint_warnings.hpp"
#include "sparse_rk.hpp"

using namespace stsp;

namespace {

IntegratorOptions opts(Method m, double rtol = 1e-10, double atol = 1e-12) {
  IntegratorOptions o;
  o.method = m;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// Classical RK4 in long double with a tiny fixed step: an independent
// reference that shares no code with CVODE or Boost.Odeint.
Vec reference_rk4(const Model& m, Vec x0, double t_end, long steps) {
  using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = m.dim();
  auto f = [&](const LVec& x) {
    Vec xd = x.cast<double>(), fd(n);
    // The model evaluates in double; the stepping error is what we control.
    m.rhs(0.0, xd, fd);
    return LVec(fd.cast<long double>());
  };
  LVec x = x0.cast<long double>();
  const long double h = static_cast<long double>(t_end) / steps;
  for (long k = 0; k < steps; ++k) {
    const LVec k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x.cast<double>();
}

std::unique_ptr<Model> preset_model(const std::string& name) {
  return make_model("stsp", select_presets(load_presets(), name).at(0).apply());
}

const Method kAll[] = {Method::Bdf, Method::Adams, Method::Dopri5, Method::Rosenbrock4,
                       Method::Rkf78};

}  // namespace

TEST(Integrators, StuartLandauMatchesClosedForm) {
  // r(t)^2 = λ r0^2 e^{2λt} / (λ + r0^2 (e^{2λt} - 1)), θ(t) = θ0 + ω t.
  const double lambda = 0.7, omega = 2.3;
  StuartLandau m(lambda, omega);
  const Vec x0 = (Vec(2) << 0.05, 0.0).finished();
  for (Method meth : kAll) {
    auto integ = make_integrator(m, opts(meth));
    integ->reset(0, x0);
    for (double t : {0.5, 3.0, 10.0}) {
      integ->advance(t);
      const double e = std::exp(2 * lambda * t), r0s = 0.0025;
      const double r = std::sqrt(lambda * r0s * e / (lambda + r0s * (e - 1)));
      const Vec exact = (Vec(2) << r * std::cos(omega * t), r * std::sin(omega * t)).finished();
      EXPECT_LT((integ->state() - exact).norm(), 2e-8) << method_name(meth) << " t=" << t;
    }
  }
}

TEST(Integrators, VanDerPolAndLorenzMatchIndependentReference) {
  VanDerPol vdp(1.0);
  const Vec ref_vdp = reference_rk4(vdp, vdp.default_initial_state(), 10.0, 200000);
  Lorenz lor;
  const Vec ref_lor = reference_rk4(lor, lor.default_initial_state(), 2.0, 400000);
  for (Method meth : kAll) {
    auto a = make_integrator(vdp, opts(meth));
    a->reset(0, vdp.default_initial_state());
    a->advance(10.0);
    EXPECT_LT((a->state() - ref_vdp).norm(), 1e-7) << method_name(meth);
    auto b = make_integrator(lor, opts(meth));
    b->reset(0, lor.default_initial_state());
    b->advance(2.0);
    EXPECT_LT((b->state() - ref_lor).norm() / ref_lor.norm(), 1e-7) << method_name(meth);
  }
}

TEST(Integrators, CvodeAndOdeintAgreeOnC1) {
  const auto m = preset_model("C1");
  const Vec x0 = m->default_initial_state();
  auto ref = make_integrator(*m, opts(Method::Bdf, 1e-11, 1e-13));
  ref->reset(0, x0);
  ref->advance(20.0);
  for (Method meth : kAll) {
    auto integ = make_integrator(*m, opts(meth, 1e-10, 1e-12));
    integ->reset(0, x0);
    integ->advance(20.0);
    // 20 s of the network amplifies local errors moderately; 1e-6 is far
    // above the tolerance-driven error and far below any real disagreement.
    EXPECT_LT((integ->state() - ref->state()).cwiseAbs().maxCoeff(), 1e-5 * ref->state().norm())
        << method_name(meth);
  }
}

TEST(Integrators, SynapticVariablesStayInTheirIntervals) {
  for (const char* name : {"C1", "chaos-U4", "T1"}) {
    const auto m = preset_model(name);
    const int n = m->units();
    const double umax = m->parameter("umax");
    const Trajectory tr = integrate_grid(*m, m->default_initial_state(), 0, 300, 0.01, opts(Method::Bdf, 1e-8, 1e-10));
    const double slack = 1e-8;
    EXPECT_GE(tr.x.middleRows(n, n).minCoeff(), 1 - slack) << name;
    EXPECT_LE(tr.x.middleRows(n, n).maxCoeff(), umax + slack) << name;
    EXPECT_GE(tr.x.middleRows(2 * n, n).minCoeff(), -slack) << name;
    EXPECT_LE(tr.x.middleRows(2 * n, n).maxCoeff(), 1 + slack) << name;
  }
}

TEST(Integrators, PoincareSectionEventsAtExactPeriod) {
  StuartLandau m(1.0, 1.0);  // unit circle, T = 2π
  for (Method meth : kAll) {
    auto integ = make_integrator(m, opts(meth));
    EventSpec ev;
    ev.count = 1;
    ev.g = [](double, ConstVecRef x, VecRef g) { g[0] = x[1]; };
    ev.direction = {+1};
    integ->set_events(ev);
    integ->reset(0, (Vec(2) << 1.0, -1e-3).finished());
    std::vector<double> hits;
    while (hits.size() < 3) {
      const auto r = integ->advance(100.0);
      ASSERT_TRUE(r.event) << method_name(meth);
      EXPECT_EQ(r.fired.at(0), 1);
      hits.push_back(r.t);
    }
    EXPECT_NEAR(hits[1] - hits[0], 2 * std::numbers::pi, 1e-8) << method_name(meth);
    EXPECT_NEAR(hits[2] - hits[1], 2 * std::numbers::pi, 1e-8) << method_name(meth);
  }
}

TEST(Integrators, SensitivitiesGiveStuartLandauMonodromy) {
  const double lambda = 0.5, omega = 1.0, T = 2 * std::numbers::pi / omega;
  StuartLandau m(lambda, omega);
  CvodeIntegrator integ(m, opts(Method::Bdf, 1e-11, 1e-13));
  integ.enable_sensitivities(2);
  const Vec x0 = (Vec(2) << std::sqrt(lambda), 0.0).finished();
  integ.reset(0, x0, Mat::Identity(2, 2));
  integ.advance(T);
  Eigen::EigenSolver<Mat> es(integ.sensitivities());
  std::vector<double> mods{std::abs(es.eigenvalues()[0]), std::abs(es.eigenvalues()[1])};
  std::sort(mods.begin(), mods.end());
  EXPECT_NEAR(mods[1], 1.0, 1e-8);
  EXPECT_NEAR(mods[0], std::exp(-2 * lambda * T), 1e-8);
}

TEST(Integrators, SensitivitiesMatchFiniteDifferencesOfTheFlow) {
  const auto m = preset_model("chaos-U4");
  const Vec x0 = m->default_initial_state();
  const double T = 2.0;
  CvodeIntegrator integ(*m, opts(Method::Bdf, 1e-11, 1e-13));
  integ.enable_sensitivities(m->dim() + 1, {"z0"});
  Mat S0 = Mat::Zero(m->dim(), m->dim() + 1);
  S0.leftCols(m->dim()).setIdentity();
  integ.reset(0, x0, S0);
  integ.advance(T);
  const Mat S = integ.sensitivities();
  auto flow = [&](const Model& mm, const Vec& s) {
    auto it = make_integrator(mm, opts(Method::Bdf, 1e-12, 1e-14));
    it->reset(0, s);
    it->advance(T);
    return Vec(it->state());
  };
  for (int j = 0; j < m->dim(); ++j) {
    // h balances truncation (h^2) against the flow's round-off (~1e-11 / h).
    const double h = 1e-4;
    Vec xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    const Vec fd = (flow(*m, xp) - flow(*m, xm)) / (2 * h);
    EXPECT_LT((S.col(j) - fd).norm(), 5e-5 * std::max(1.0, fd.norm())) << "column " << j;
  }
  auto mp = m->clone(), mm = m->clone();
  const double z0 = m->parameter("z0"), h = 1e-4 * z0;
  mp->set_parameter("z0", z0 + h);
  mm->set_parameter("z0", z0 - h);
  const Vec fd = (flow(*mp, x0) - flow(*mm, x0)) / (2 * h);
  EXPECT_LT((S.col(m->dim()) - fd).norm(), 5e-5 * std::max(1.0, fd.norm()));
}

TEST(Integrators, FailuresNameTheFlagAndTime) {
  const auto m = preset_model("C1");
  IntegratorOptions o = opts(Method::Bdf);
  o.max_steps = 5;
  auto integ = make_integrator(*m, o);
  integ->reset(0, m->default_initial_state());
  try {
    integ->advance(100.0);
    FAIL() << "no failure reported";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CV_TOO_MUCH_WORK"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at t = "), std::string::npos) << msg;
  }
  o.method = Method::Dopri5;
  auto od = make_integrator(*m, o);
  od->reset(0, m->default_initial_state());
  EXPECT_THROW(od->advance(100.0), NumericalError);
  IntegratorOptions bad;
  bad.rtol = -1;
  EXPECT_THROW(bad.validate(), InputError);
  EXPECT_THROW(parse_method("euler"), InputError);
}

namespace {

// A network of n neurons with one of them active and unequal vesicle
// levels, so the run has a switch of the winner in it, not only a decay.
struct ActiveNetwork {
  std::unique_ptr<Model> model;
  Vec x0;
};

ActiveNetwork active_network(int n) {
  StspParameters p;
  p.n = n;
  p.umax = 3;
  p.w0 = 400;
  p.z0 = 74.4;
  ActiveNetwork a{make_model("stsp", p), {}};
  a.x0 = a.model->default_initial_state();
  a.x0.head(n).setConstant(-10.0);
  a.x0[0] = 10.0;
  return a;
}

// States on a grid of times with CVODE BDF and the given linear solver.
Mat bdf_samples(const Model& m, const Vec& x0, LinearSolver solver, double rtol, double atol,
                const std::vector<double>& times, IntegratorStats* stats = nullptr) {
  IntegratorOptions o = opts(Method::Bdf, rtol, atol);
  o.linear_solver = solver;
  auto integ = make_integrator(m, o);
  integ->reset(0, x0);
  Mat out(m.dim(), static_cast<Eigen::Index>(times.size()));
  for (std::size_t k = 0; k < times.size(); ++k) {
    integ->advance(times[k]);
    out.col(static_cast<Eigen::Index>(k)) = integ->state();
  }
  if (stats) *stats = integ->stats();
  return out;
}

}  // namespace

// The Krylov path (SPGMR, J v from the structured Jacobian, preconditioned by
// its exact shifted solve) and the dense LU path integrate the same
// trajectory: each stays within a small multiple of the tolerance of a
// reference at a 1000 times tighter tolerance, for 3 and for 50 neurons.
TEST(Integrators, KrylovAndDenseNewtonSolversGiveTheSameTrajectory) {
  const std::vector<double> times{0.5, 1.0, 2.0, 3.0, 5.0};
  for (int n : {3, 50}) {
    const auto net = active_network(n);
    const Model& m = *net.model;
    const double rtol = 1e-8, atol = 1e-10;
    const Mat ref = bdf_samples(m, net.x0, LinearSolver::Dense, rtol * 1e-3, atol * 1e-3, times);
    IntegratorStats ks;
    const Mat dense = bdf_samples(m, net.x0, LinearSolver::Dense, rtol, atol, times);
    const Mat krylov = bdf_samples(m, net.x0, LinearSolver::Krylov, rtol, atol, times, &ks);
    const double scale = ref.cwiseAbs().maxCoeff();
    const double err_dense = (dense - ref).cwiseAbs().maxCoeff() / scale;
    const double err_krylov = (krylov - ref).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(err_dense, 5e-7) << "n = " << n;
    EXPECT_LT(err_krylov, 5e-7) << "n = " << n;
    EXPECT_LT((krylov - dense).cwiseAbs().maxCoeff() / scale, 5e-7) << "n = " << n;
    // The winner changed: the run is not a decay to rest.
    EXPECT_GT((ref.col(4) - ref.col(0)).cwiseAbs().maxCoeff(), 1.0) << "n = " << n;
    // An exact preconditioner leaves GMRES about one iteration per Newton
    // iteration; without it, the iteration count would grow with the
    // stiffness of the inhibition.
    EXPECT_GT(ks.linear_iterations, 0);
    EXPECT_LT(ks.linear_iterations, 3 * ks.rhs_evals / 2) << "n = " << n;
  }
}

// CVODES sensitivities through the Krylov solver equal the dense solver's.
TEST(Integrators, KrylovSensitivitiesMatchDense) {
  const auto net = active_network(10);
  const Model& m = *net.model;
  Mat S[2];
  int i = 0;
  for (LinearSolver solver : {LinearSolver::Dense, LinearSolver::Krylov}) {
    IntegratorOptions o = opts(Method::Bdf, 1e-10, 1e-12);
    o.linear_solver = solver;
    CvodeIntegrator integ(m, o);
    integ.enable_sensitivities(3, {"z0"});
    Mat S0 = Mat::Zero(m.dim(), 3);
    S0(0, 0) = S0(m.dim() - 1, 1) = 1.0;
    integ.reset(0, net.x0, S0);
    integ.advance(1.0);
    S[i++] = integ.sensitivities();
  }
  EXPECT_LT((S[1] - S[0]).cwiseAbs().maxCoeff() / S[0].cwiseAbs().maxCoeff(), 1e-8);
}

// Without a structured Jacobian (the reference systems) Krylov runs
// unpreconditioned with rhs_tangent's J v and still meets the reference.
TEST(Integrators, KrylovWithoutStructureMatchesReference) {
  VanDerPol vdp(1.0);
  const Vec ref = reference_rk4(vdp, vdp.default_initial_state(), 10.0, 200000);
  IntegratorOptions o = opts(Method::Bdf);
  o.linear_solver = LinearSolver::Krylov;
  auto integ = make_integrator(vdp, o);
  integ->reset(0, vdp.default_initial_state());
  integ->advance(10.0);
  EXPECT_LT((integ->state() - ref).norm(), 1e-7);
  EXPECT_GT(integ->stats().linear_iterations, 0);
}

TEST(Integrators, AutoLinearSolverIsDenseForSmallSystemsKrylovForNetworks) {
  const auto small = active_network(3), large = active_network(kKrylovFromDim);
  EXPECT_EQ(choose_linear_solver(*small.model, LinearSolver::Auto), LinearSolver::Dense);
  EXPECT_EQ(choose_linear_solver(*large.model, LinearSolver::Auto), LinearSolver::Krylov);
  Lorenz lor;
  EXPECT_EQ(choose_linear_solver(lor, LinearSolver::Auto), LinearSolver::Dense);
  EXPECT_EQ(choose_linear_solver(lor, LinearSolver::Krylov), LinearSolver::Krylov);
  EXPECT_EQ(parse_linear_solver("krylov"), LinearSolver::Krylov);
  EXPECT_THROW(parse_linear_solver("gmres"), InputError);
}

// A dense Jacobian too large for memory is refused with one line naming the
// dimension and the limit, before anything is allocated.
TEST(Integrators, DenseSolverRefusesHugeSystems) {
  const int n = kMaxDenseDim / 3 + 1;
  const auto net = active_network(n);
  IntegratorOptions o = opts(Method::Bdf);
  o.linear_solver = LinearSolver::Dense;
  try {
    auto integ = make_integrator(*net.model, o);
    FAIL() << "dense solver of dimension " << net.model->dim() << " accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(std::to_string(net.model->dim())), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(kMaxDenseDim)), std::string::npos) << msg;
  }
  o.linear_solver = LinearSolver::Auto;
  EXPECT_NO_THROW(make_integrator(*net.model, o));
}

// RKF78 has no interpolant: a state between steps is one RKF78 step from
// the step's start. Many output times a step and two event functions
// crossing in one long step (the earlier reported first, then the other),
// against the closed form and against Dopri5.
namespace {

// x2 rising through 0.02 (event 0) and through 0 (event 1).
EventSpec rising_through_0_and_002() {
  EventSpec ev;
  ev.count = 2;
  ev.g = [](double, ConstVecRef x, VecRef g) {
    g[0] = x[1] - 0.02;
    g[1] = x[1];
  };
  ev.direction = {+1, +1};
  return ev;
}

}  // namespace

TEST(Integrators, Rkf78StatesBetweenItsStepsAndItsEvents) {
  EXPECT_EQ(parse_method("rkf78"), Method::Rkf78);
  EXPECT_EQ(method_name(Method::Rkf78), "rkf78");
  EXPECT_FALSE(is_cvode(Method::Rkf78));
  const double lambda = 0.7, omega = 2.3;
  StuartLandau m(lambda, omega);
  const Vec x0 = (Vec(2) << 0.05, 0.0).finished();
  auto integ = make_integrator(m, opts(Method::Rkf78));
  integ->reset(0, x0);
  for (int k = 1; k <= 400; ++k) {
    const double t = 0.025 * k;
    integ->advance(t);
    const double e = std::exp(2 * lambda * t), r0s = 0.0025;
    const double r = std::sqrt(lambda * r0s * e / (lambda + r0s * (e - 1)));
    const Vec exact = (Vec(2) << r * std::cos(omega * t), r * std::sin(omega * t)).finished();
    ASSERT_LT((integ->state() - exact).norm(), 2e-8) << "t = " << t;
  }
  EXPECT_LT(integ->stats().steps, 200) << "several output times a step";

  StuartLandau circle(1.0, 1.0);
  auto events = [&](Method meth, double rtol) {
    auto it = make_integrator(circle, opts(meth, rtol, 1e-2 * rtol));
    it->set_events(rising_through_0_and_002());
    it->reset(0, (Vec(2) << 1.0, -0.05).finished());
    std::vector<std::pair<double, int>> hits;
    while (hits.size() < 4) {
      const auto r = it->advance(100.0);
      if (!r.event) break;
      hits.emplace_back(r.t, r.fired.at(0) != 0 ? 0 : 1);
      EXPECT_EQ(r.fired.at(0) + r.fired.at(1), 1);
    }
    return std::pair{hits, it->stats().steps};
  };
  const auto [reference, ref_steps] = events(Method::Dopri5, 1e-12);
  const auto [loose, loose_steps] = events(Method::Rkf78, 1e-6);
  const auto [tight, tight_steps] = events(Method::Rkf78, 1e-12);
  ASSERT_EQ(reference.size(), 4u);
  ASSERT_EQ(loose.size(), 4u);
  ASSERT_EQ(tight.size(), 4u);
  // x2 = 0 is crossed before x2 = 0.02 in every turn, 0.02 rad later: within
  // one step of the loose run, whose steps are some 0.6 rad long.
  EXPECT_LT(loose_steps, 30);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(reference[i].second, static_cast<int>(1 - i % 2)) << i;
    EXPECT_EQ(loose[i].second, reference[i].second) << i;
    EXPECT_EQ(tight[i].second, reference[i].second) << i;
    EXPECT_NEAR(loose[i].first, reference[i].first, 1e-5) << i;
    EXPECT_NEAR(tight[i].first, reference[i].first, 1e-11) << i;
  }
  EXPECT_LT(tight_steps, ref_steps / 3);

  // What the roots cost: the same run with and without the events (the same
  // steps), 32 roots in 100 s. Regula falsi needs a handful of states per
  // root, each one RKF78 step of 13 right-hand sides; left to bisection once
  // its point sits on the bracket's end (as it does within round-off of the
  // root), it needed some 27.
  for (double rtol : {1e-6, 1e-12}) {
    SCOPED_TRACE(::testing::Message() << "rtol " << rtol);
    auto run = [&](bool with_events) {
      auto it = make_integrator(circle, opts(Method::Rkf78, rtol, 1e-2 * rtol));
      if (with_events) it->set_events(rising_through_0_and_002());
      it->reset(0, (Vec(2) << 1.0, -0.05).finished());
      int roots = 0;
      while (it->advance(100.0).event) ++roots;
      return std::pair{roots, it->stats()};
    };
    const auto [roots, with] = run(true);
    const auto [none, without] = run(false);
    ASSERT_EQ(roots, 32);
    EXPECT_EQ(none, 0);
    EXPECT_EQ(with.steps, without.steps);
    const double states_per_root =
        static_cast<double>(with.rhs_evals - without.rhs_evals) / (13.0 * roots);
    EXPECT_LT(states_per_root, 10.0);
  }
}

namespace {

// dx/dt = -x, except that component `bad` of f turns to `value` (NaN or an
// infinity) from t = 0.5 on. Nine components take odeint's fixed-size state
// (the three-neuron network's), two the dynamic one.
class TurnsNonFinite final : public Model {
 public:
  TurnsNonFinite(int n, int bad, double value) : n_(n), bad_(bad), value_(value) {}
  std::string name() const override { return "turns-non-finite"; }
  int dim() const override { return n_; }
  std::vector<std::string> state_names() const override {
    std::vector<std::string> s;
    for (int i = 0; i < n_; ++i) s.push_back(fmt::format("x{}", i + 1));
    return s;
  }
  Vec default_initial_state() const override { return Vec::Ones(n_); }
  void rhs(double t, ConstVecRef x, VecRef f) const override {
    f = -x;
    if (t >= 0.5) f[bad_] = value_;
  }
  void jacobian(double, ConstVecRef, MatRef J) const override { J = -Mat::Identity(n_, n_); }
  std::vector<std::string> parameter_names() const override { return {}; }
  double parameter(const std::string& p) const override { throw InputError("no parameter " + p); }
  void set_parameter(const std::string& p, double) override {
    throw InputError("no parameter " + p);
  }
  void parameter_derivative(const std::string& p, double, ConstVecRef, VecRef) const override {
    throw InputError("no parameter " + p);
  }
  std::unique_ptr<Model> clone() const override { return std::make_unique<TurnsNonFinite>(*this); }

 private:
  int n_, bad_;
  double value_;
};

}  // namespace

TEST(Integrators, OdeintStopsAtANonFiniteDerivative) {
  const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (Method meth : {Method::Dopri5, Method::Rosenbrock4, Method::Rkf78}) {
    for (int n : {2, 9}) {
      for (int bad = 0; bad < n; ++bad) {
        for (double v : values) {
          SCOPED_TRACE(::testing::Message()
                       << method_name(meth) << " n = " << n << " component " << bad << " value " << v);
          const TurnsNonFinite m(n, bad, v);
          IntegratorOptions o = opts(meth, 1e-8, 1e-10);
          // RKF78's steps, long on this smooth flow, would reach past t = 0.5
          // from before 0.4 (it steps on past an output time).
          if (meth == Method::Rkf78) o.max_step = 0.05;
          auto integ = make_integrator(m, o);
          integ->reset(0.0, m.default_initial_state());
          integ->advance(0.4);  // finite so far
          EXPECT_TRUE(integ->state().allFinite());
          try {
            integ->advance(1.0);
            ADD_FAILURE() << "no error past t = 0.5";
          } catch (const NumericalError& e) {
            EXPECT_NE(std::string(e.what()).find("non-finite derivative"), std::string::npos)
                << e.what();
          }
        }
      }
    }
  }
}

namespace {

STSP_ODEINT_WARNINGS_OFF  // odeint's RKF78 (see odeint_warnings.hpp)

namespace odeint = boost::numeric::odeint;

// Lorenz on any state container: chaos turns a difference in the last bit
// into one in the first digits within a few hundred steps.
template <class State>
void lorenz(const State& x, State& dx, double) {
  dx[0] = 10.0 * (x[1] - x[0]);
  dx[1] = x[0] * (28.0 - x[2]) - x[1];
  dx[2] = x[0] * x[1] - 8.0 / 3.0 * x[2];
}

// Controlled steps (the sums into fresh buffers) and plain in-place steps
// (odeint sums the solution into the state it reads) of the sparse RKF78
// against odeint's own, compared bit for bit after every step.
template <class State>
void expect_sparse_rkf78_is_odeints(State x) {
  auto ours = odeint::make_controlled(1e-10, 1e-10, detail::SparseRkf78<State>());
  auto theirs = odeint::make_controlled(1e-10, 1e-10, odeint::runge_kutta_fehlberg78<State>());
  State y = x;
  double t = 0, s = 0, h = 1e-3, g = 1e-3;
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto a = ours.try_step(lorenz<State>, x, t, h);
    const auto b = theirs.try_step(lorenz<State>, y, s, g);
    ASSERT_EQ(a, b) << "step " << i;
    ASSERT_EQ(t, s) << "step " << i;
    ASSERT_EQ(h, g) << "step " << i;
    for (std::size_t k = 0; k < x.size(); ++k) ASSERT_EQ(x[k], y[k]) << "step " << i;
    accepted += a == odeint::success;
  }
  EXPECT_GT(t, 20.0);  // well into the chaos
  EXPECT_GT(accepted, 1000);
  detail::SparseRkf78<State> plain_ours;
  odeint::runge_kutta_fehlberg78<State> plain_theirs;
  for (int i = 0; i < 500; ++i) {
    plain_ours.do_step(lorenz<State>, x, t, 1e-3);
    plain_theirs.do_step(lorenz<State>, y, t, 1e-3);
    t += 1e-3;
    for (std::size_t k = 0; k < x.size(); ++k) ASSERT_EQ(x[k], y[k]) << "plain step " << i;
  }
}

STSP_ODEINT_WARNINGS_ON

}  // namespace

// odeint's stage sums reach the sparse sum (not the element loop, which
// would give the same bits and hide that nothing is skipped).
static_assert(detail::kSparseTerms<odeint::detail::generic_rk_scale_sum<
                  4, detail::SparseOperations, double, double>> == 5);
static_assert(detail::kSparseTerms<odeint::default_operations::rel_error<double>> == 0);

// The RKF78 that skips its tableau's zero weights is odeint's, bit for bit,
// on fixed-size (array_algebra) and dynamic (range_algebra) states, where
// the compiler does not fuse multiply-adds (see sparse_rk.hpp).
TEST(Integrators, SparseRkf78IsOdeintsRkf78BitForBit) {
#ifdef __FP_FAST_FMA
  GTEST_SKIP() << "fused multiply-adds: odeint's longer sums fuse differently";
#endif
  expect_sparse_rkf78_is_odeints(std::array<double, 3>{1.0, 1.0, 20.0});
  expect_sparse_rkf78_is_odeints(std::vector<double>{1.0, 1.0, 20.0});
}
