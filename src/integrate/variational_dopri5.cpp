// The Dopri5 carrier of the variational flow: Boost.Odeint's Dormand-Prince
// 5(4) on z = (x, vec V, s, q). An explicit method needs no Jacobian of the
// augmented system (which would take second derivatives of f), and, unlike a
// multistep method, loses nothing when the tangent vectors are replaced: the
// step size carries over.
#include <boost/numeric/odeint.hpp>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "stsp/core/error.hpp"
#include "variational_carrier.hpp"

namespace stsp::detail {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

// odeint's default error norm, max_i |err_i| / (atol + rtol (|z_i| + |h| |z_i'|)),
// over the state (the first n components of z) and, unless `derivatives`
// is 0, over the rest of z with its terms divided by `derivative_factor`.
// Without them the derivatives ride along on the state's steps, as CVODES
// does with sensitivity error control off.
class StateErrorChecker {
 public:
  using value_type = double;
  // Odeint's controlled stepper names error_checker_type() as a default
  // argument, which clang instantiates; every use passes the tolerances.
  StateErrorChecker() : StateErrorChecker(1e-6, 1e-6, 0, 0, 1.0) {}
  StateErrorChecker(double eps_abs, double eps_rel, std::size_t n, std::size_t derivatives,
                    double derivative_factor)
      : abs_(eps_abs), rel_(eps_rel), n_(n), end_(n + derivatives),
        inv_factor_(1.0 / derivative_factor) {}
  template <class Algebra, class StateT, class Deriv, class Err, class Time>
  double error(Algebra&, const StateT& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    auto term = [&](std::size_t i) {
      return std::abs(x_err[i]) /
             (abs_ + rel_ * (std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i])));
    };
    double e = 0;
    for (std::size_t i = 0; i < n_; ++i) e = std::max(e, term(i));
    for (std::size_t i = n_; i < end_; ++i) e = std::max(e, term(i) * inv_factor_);
    return e;
  }

 private:
  double abs_, rel_;
  std::size_t n_, end_;
  double inv_factor_;
};

class Dopri5Carrier final : public VariationalFlow::Carrier {
 public:
  using Controlled =
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>, StateErrorChecker,
                                     odeint::default_step_adjuster<double, double>>;

  Dopri5Carrier(const Model& m, const VariationalFlowOptions& o)
      : m_(m), o_(o), n_(m.dim()), dfdp_(n_) {}

  void reset(double t0, ConstVecRef x0, const Mat& V0, bool with_p) override {
    k_ = static_cast<int>(V0.cols());
    with_parameter = with_p;
    cols_ = k_ + (with_p ? 1 : 0);
    const std::size_t size = static_cast<std::size_t>(n_ + n_ * cols_ + (o_.divergence ? 1 : 0));
    z_.assign(size, 0.0);
    Eigen::Map<Vec>(z_.data(), n_) = x0;
    if (k_ > 0) Eigen::Map<Mat>(z_.data() + n_, n_, k_) = V0;
    // odeint sizes its work vectors once, on the first step: a new layout
    // needs a new stepper.
    if (!stepper_ || size != size_) {
      const std::size_t n = static_cast<std::size_t>(n_);
      const std::size_t derivatives = o_.error_control == ErrorControl::State ? 0 : size - n;
      stepper_.emplace(StateErrorChecker(o_.integrator.atol, o_.integrator.rtol, n, derivatives,
                                         o_.tangent_tolerance),
                       odeint::default_step_adjuster<double, double>(o_.integrator.max_step));
      size_ = size;
    }
    // The state changed under the FSAL stepper: its stored derivative is stale.
    stepper_->reset();
    t = t0;
    if (!o_.keep_step_size) dt_ = 0;  // chosen by the next advance
    read();
  }

  void advance(double t1, std::vector<Mat>* factors) override {
    auto sys = [this](const State& z, State& dz, double tt) { rhs(z, dz, tt); };
    if (dt_ <= 0) dt_ = o_.first_step > 0 ? o_.first_step : (t1 - t) / 100.0;
    if (factors) factors->clear();
    Eigen::Map<Mat> Vz(z_.data() + n_, n_, k_);
    // A factor every few steps: short enough that no tangent direction is
    // contracted past round-off relative to another within one factor.
    const int block = std::max(kStepsPerFactor, n_);
    int in_block = 0;
    long taken = 0;
    while (t < t1) {
      // Land on t1 exactly; a truncated step does not shrink the step size
      // the controller has learned.
      const bool last = dt_ >= t1 - t;
      double h = last ? t1 - t : dt_;
      odeint::controlled_step_result r;
      try {
        r = stepper_->try_step(sys, z_, t, h);
      } catch (const odeint::step_adjustment_error& e) {
        throw NumericalError(fmt::format("Dopri5: {}", e.what()));
      }
      if (r == odeint::success) {
        ++totals.steps;
        if (last) t = t1;  // no round-off drift past the end
        if (!last || h > dt_) dt_ = h;
        if (factors && ++in_block == block && t < t1) {
          factors->push_back(Vz);
          Vz.setIdentity();
          stepper_->reset();  // the stored derivative belongs to the old tangents
          in_block = 0;
        }
      } else {
        ++totals.error_test_failures;
        dt_ = h;
      }
      if (++taken > o_.integrator.max_steps)
        throw NumericalError(fmt::format("Dopri5: more than {} steps before t = {:.10g}, at t = {:.10g}",
                                         o_.integrator.max_steps, t1, t));
      if (!(dt_ > 1e-14 * std::max(1.0, std::abs(t))))
        throw NumericalError(
            fmt::format("Dopri5: step size collapsed to {:.3g} at t = {:.10g}", dt_, t));
    }
    read();
    if (factors) {
      factors->push_back(V);
      V = monodromy_from_segments(*factors);
    }
  }

 private:
  static constexpr int kStepsPerFactor = 16;

  void rhs(const State& z, State& dz, double tt) {
    ++totals.rhs_evals;
    Eigen::Map<const Vec> xz(z.data(), n_);
    Eigen::Map<Vec> f(dz.data(), n_);
    double div = 0;
    if (cols_ > 0) {
      ++totals.jac_evals;
      // The model's tangent product: for the network O(N) per column, where
      // the Jacobian itself is more than half zeros.
      Eigen::Map<Mat> dS(dz.data() + n_, n_, cols_);
      div = m_.rhs_tangent(tt, xz, Eigen::Map<const Mat>(z.data() + n_, n_, cols_), f, dS);
      if (with_parameter) {
        m_.parameter_derivative(o_.parameter, tt, xz, dfdp_);
        dS.col(cols_ - 1) += dfdp_;
      }
    } else {
      m_.rhs(tt, xz, f);
      if (o_.divergence) div = m_.divergence(tt, xz);
    }
    if (o_.divergence) dz.back() = div;
    if (!f.allFinite())
      throw NumericalError(fmt::format("Dopri5: non-finite derivative at t = {:.10g}", tt));
  }

  void read() {
    x = Eigen::Map<const Vec>(z_.data(), n_);
    V = Eigen::Map<const Mat>(z_.data() + n_, n_, k_);
    if (with_parameter) s = Eigen::Map<const Vec>(z_.data() + n_ + n_ * k_, n_);
    else s.resize(0);
    q = o_.divergence ? z_.back() : 0.0;
  }

  const Model& m_;
  VariationalFlowOptions o_;
  int n_, k_ = 0, cols_ = 0;
  Vec dfdp_;
  State z_;
  std::optional<Controlled> stepper_;
  std::size_t size_ = 0;  // of z
  double dt_ = 0;
};

}  // namespace

std::unique_ptr<VariationalFlow::Carrier> make_dopri5_carrier(const Model& m,
                                                              const VariationalFlowOptions& o) {
  return std::make_unique<Dopri5Carrier>(m, o);
}

}  // namespace stsp::detail
