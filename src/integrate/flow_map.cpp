// The flow map and its derivatives, the building block of shooting.
#include <boost/numeric/odeint.hpp>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "stsp/integrate/cvode_integrator.hpp"
#include "stsp/core/error.hpp"
#include "stsp/integrate/flow_map.hpp"

namespace stsp {

namespace odeint = boost::numeric::odeint;

struct FlowMap::Backend {
  virtual ~Backend() = default;
  // Returns the internal steps taken. With factors, dx0 is also non-null.
  virtual long run(ConstVecRef x0, double tau, VecRef out, Mat* dx0, Vec* dp,
                   std::vector<Mat>* factors) = 0;
};

namespace {

// Two CVODES instances, so switching between plain and sensitivity runs never
// rebuilds the solver memory.
class CvodesFlow final : public FlowMap::Backend {
 public:
  CvodesFlow(const Model& m, const IntegratorOptions& o, const std::string& parameter)
      : n_(m.dim()), has_param_(!parameter.empty()), plain_(m, o), sens_(m, o) {
    const int cols = n_ + (has_param_ ? 1 : 0);
    sens_.enable_sensitivities(cols, has_param_ ? std::vector<std::string>{parameter}
                                                : std::vector<std::string>{});
    S0_ = Mat::Zero(n_, cols);
    S0_.leftCols(n_).setIdentity();
  }
  long run(ConstVecRef x0, double tau, VecRef out, Mat* dx0, Vec* dp,
           std::vector<Mat>* factors) override {
    if (!dx0 && !dp) {
      plain_.reset(0.0, x0);  // CVodeReInit also zeroes the step counter
      plain_.advance(tau);
      out = plain_.state();
      return plain_.stats().steps;
    }
    // CVODES cannot reset its sensitivities mid-step, so factors are cut at
    // fixed times, restarting the solver there (a few extra steps each).
    const int pieces = factors ? kCvodesFactors : 1;
    if (factors) factors->clear();
    Mat S0 = S0_;
    Vec x = x0;
    long steps = 0;
    for (int k = 1; k <= pieces; ++k) {
      const double t0 = tau * (k - 1) / pieces, t1 = k == pieces ? tau : tau * k / pieces;
      sens_.reset(t0, x, S0);
      sens_.advance(t1);
      steps += sens_.stats().steps;
      x = sens_.state();
      const Mat& S = sens_.sensitivities();
      if (factors) factors->push_back(S.leftCols(n_));
      else if (dx0) *dx0 = S.leftCols(n_);
      if (has_param_) S0.col(n_) = S.col(n_);  // inhomogeneous: carried, not reset
    }
    out = x;
    if (factors) *dx0 = monodromy_from_segments(*factors);
    if (dp) *dp = S0.col(n_);
    return steps;
  }

 private:
  static constexpr int kCvodesFactors = 16;
  int n_;
  bool has_param_;
  CvodeIntegrator plain_, sens_;
  Mat S0_;
};

// odeint's default error norm, restricted to the first n components: the
// step size follows the state alone, and the sensitivities ride along on the
// same steps (as CVODES does with sensitivity error control off). The
// accuracy of the result is checked where it matters, by the trivial Floquet
// multiplier and by comparison with CVODES in the tests.
class StateErrorChecker {
 public:
  using value_type = double;
  StateErrorChecker(double eps_abs, double eps_rel, std::size_t n)
      : abs_(eps_abs), rel_(eps_rel), n_(n) {}
  template <class Algebra, class State, class Deriv, class Err, class Time>
  double error(Algebra&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double e = 0;
    for (std::size_t i = 0; i < n_; ++i)
      e = std::max(e, std::abs(x_err[i]) /
                          (abs_ + rel_ * (std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]))));
    return e;
  }

 private:
  double abs_, rel_;
  std::size_t n_;
};

// State, n x n sensitivity matrix and the parameter column in one vector.
class Dopri5Flow final : public FlowMap::Backend {
 public:
  using State = std::vector<double>;
  using Stepper = odeint::runge_kutta_dopri5<State>;
  using Controlled =
      odeint::controlled_runge_kutta<Stepper, StateErrorChecker,
                                     odeint::default_step_adjuster<double, double>>;

  Dopri5Flow(const Model& m, const IntegratorOptions& o, std::string parameter)
      : model_(m), n_(m.dim()), opts_(o), parameter_(std::move(parameter)), dfdp_(n_) {}

  long run(ConstVecRef x0, double tau, VecRef out, Mat* dx0, Vec* dp,
           std::vector<Mat>* factors) override {
    const bool sens = dx0 || dp;
    const bool with_p = dp != nullptr;
    const int n = n_;
    const long cols = sens ? n + (with_p ? 1 : 0) : 0;
    State s(static_cast<std::size_t>(n + n * cols), 0.0);
    Eigen::Map<Vec>(s.data(), n) = x0;
    Eigen::Map<Mat> Sx(s.data() + n, n, sens ? n : 0);
    Sx.setIdentity();
    auto rhs = [&](const State& y, State& dy, double t) {
      Eigen::Map<const Vec> x(y.data(), n);
      Eigen::Map<Vec> f(dy.data(), n);
      if (sens) {
        Eigen::Map<Mat> dS(dy.data() + n, n, cols);
        model_.rhs_tangent(t, x, Eigen::Map<const Mat>(y.data() + n, n, cols), f, dS);
        if (with_p) {
          model_.parameter_derivative(parameter_, t, x, dfdp_);
          dS.col(n) += dfdp_;
        }
      } else {
        model_.rhs(t, x, f);
      }
      if (!f.allFinite())
        throw NumericalError(fmt::format("Dopri5 flow: non-finite derivative at t = {:.10g}", t));
    };
    Controlled stepper(StateErrorChecker(opts_.atol, opts_.rtol, static_cast<std::size_t>(n)),
                       odeint::default_step_adjuster<double, double>(opts_.max_step));
    if (factors) factors->clear();
    // A factor every few steps: short enough that no tangent direction is
    // contracted past round-off relative to another within one factor.
    const int block = std::max(kStepsPerFactor, n);
    int in_block = 0;
    long steps = 0, rejected = 0;
    double t = 0.0, dt = tau / 100.0;
    while (t < tau) {
      // Land on tau exactly; a truncated step does not shrink the step size
      // the controller has learned.
      const bool last = dt >= tau - t;
      double h = last ? tau - t : dt;
      odeint::controlled_step_result r;
      try {
        r = stepper.try_step(rhs, s, t, h);
      } catch (const odeint::step_adjustment_error& e) {
        throw NumericalError(fmt::format("Dopri5 flow: {}", e.what()));
      }
      if (r == odeint::success) {
        if (last) t = tau;
        if (!last || h > dt) dt = h;
        if (++steps > opts_.max_steps)
          throw NumericalError(fmt::format("Dopri5 flow: more than {} steps before t = {:.10g}",
                                           opts_.max_steps, tau));
        if (factors && ++in_block == block && t < tau) {
          factors->push_back(Sx);
          Sx.setIdentity();
          stepper.reset();  // the stored derivative (FSAL) belongs to the old tangents
          in_block = 0;
        }
      } else {
        dt = h;
        if (++rejected > opts_.max_steps || !(dt > 1e-14 * std::max(1.0, std::abs(tau))))
          throw NumericalError(
              fmt::format("Dopri5 flow: step size collapsed to {:.3g} at t = {:.10g}", dt, t));
      }
    }
    out = Eigen::Map<const Vec>(s.data(), n);
    if (!out.allFinite()) throw NumericalError("Dopri5 flow: state became non-finite");
    if (factors) {
      factors->push_back(Sx);
      *dx0 = monodromy_from_segments(*factors);
    } else if (dx0) {
      *dx0 = Sx;
    }
    if (dp) *dp = Eigen::Map<const Vec>(s.data() + n + n * n, n);
    return steps;
  }

 private:
  static constexpr int kStepsPerFactor = 16;
  const Model& model_;
  int n_;
  IntegratorOptions opts_;
  std::string parameter_;
  Vec dfdp_;
};

}  // namespace

Mat monodromy_from_segments(const std::vector<Mat>& segs) {
  if (segs.empty()) throw InputError("monodromy needs at least one segment");
  Mat M = segs.front();
  for (std::size_t k = 1; k < segs.size(); ++k) M = segs[k] * M;
  return M;
}

FlowMap::FlowMap(const Model& m, const IntegratorOptions& opts, std::string parameter)
    : model_(m), parameter_(std::move(parameter)) {
  opts.validate();
  if (!parameter_.empty()) (void)m.parameter(parameter_);  // rejects unknown names
  switch (opts.method) {
    case Method::Bdf:
    case Method::Adams: backend_ = std::make_unique<CvodesFlow>(m, opts, parameter_); break;
    case Method::Dopri5: backend_ = std::make_unique<Dopri5Flow>(m, opts, parameter_); break;
    case Method::Rosenbrock4:
      throw InputError(
          "integrator 'rosenbrock4' cannot give the flow's derivatives; use bdf, adams or dopri5");
  }
}

FlowMap::~FlowMap() = default;

void FlowMap::evaluate(ConstVecRef x0, double tau, VecRef out, Mat* dx0, Vec* dp,
                       std::vector<Mat>* factors) {
  model_.check_state(x0, "flow-map start");
  if (!(std::isfinite(tau) && tau > 0))
    throw NumericalError(fmt::format("flow map asked for a time span {} (must be > 0)", tau));
  if (dp && parameter_.empty())
    throw InputError("flow map: d/dp requested but no parameter was named");
  Mat product;
  if (factors && !dx0) dx0 = &product;
  steps_ += backend_->run(x0, tau, out, dx0, dp, factors);
}

}  // namespace stsp
