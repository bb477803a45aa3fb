// The Boost.Odeint carrier of the tangent flow: Dormand-Prince 5(4) on the
// augmented state z = (x, q, vec V), x' = f, q' = tr J, V' = J V. An explicit
// method needs no Jacobian of the augmented system (which would take second
// derivatives of f), and, unlike a multistep method, loses nothing when the
// tangent vectors are replaced every interval: the step size carries over.
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "tangent_flow.hpp"
#include "stsp/core/error.hpp"

namespace stsp::detail {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

class OdeintTangentFlow final : public TangentFlow {
 public:
  OdeintTangentFlow(const Model& m, int k, const IntegratorOptions& o)
      : m_(m), n_(m.dim()), k_(k), opts_(o),
        stepper_(odeint::make_controlled(o.atol, o.rtol, o.max_step > 0 ? o.max_step : 0.0,
                                         odeint::runge_kutta_dopri5<State>())),
        z_(static_cast<std::size_t>(n_ + 1 + n_ * k)), x_(n_), V_(n_, k) {}

  void reset(double t0, ConstVecRef x0, const Mat& V0) override {
    m_.check_state(x0, "tangent-flow start");
    Eigen::Map<Vec>(z_.data(), n_) = x0;
    z_[static_cast<std::size_t>(n_)] = 0.0;
    Eigen::Map<Mat>(z_.data() + n_ + 1, n_, k_) = V0;
    t_ = t0;
    if (dt_ <= 0) dt_ = 1e-4;  // the controller finds its step within a few steps
    // The state changed under the FSAL stepper: its cached derivative is stale.
    stepper_.reset();
    read();
  }

  void advance(double t1) override {
    auto sys = [this](const State& z, State& dz, double t) {
      ++rhs_evals_;
      Eigen::Map<const Vec> x(z.data(), n_);
      Eigen::Map<Vec> fx(dz.data(), n_);
      // The model's tangent product: for the network O(N) per tangent
      // vector, where the Jacobian itself is more than half zeros.
      Eigen::Map<Mat> W(dz.data() + n_ + 1, n_, k_);
      dz[static_cast<std::size_t>(n_)] =
          m_.rhs_tangent(t, x, Eigen::Map<const Mat>(z.data() + n_ + 1, n_, k_), fx, W);
      if (!fx.allFinite())
        throw NumericalError(fmt::format("odeint: non-finite derivative at t = {:.10g}", t));
    };
    long taken = 0;
    while (t_ < t1) {
      // Land on t1 exactly; a truncated step does not shrink the step size
      // the controller has learned.
      const bool truncated = dt_ >= t1 - t_;
      double h = truncated ? t1 - t_ : dt_;
      const auto res = stepper_.try_step(sys, z_, t_, h);
      if (res == odeint::success) {
        ++steps_;
        if (truncated) t_ = t1;  // no round-off drift past the interval end
        if (!truncated || h > dt_) dt_ = h;
      } else {
        ++failures_;
        dt_ = h;
      }
      if (++taken > opts_.max_steps)
        throw NumericalError(fmt::format(
            "odeint: more than {} steps in one interval before t = {:.10g}, at t = {:.10g}",
            opts_.max_steps, t1, t_));
      if (!(dt_ > 1e-14 * std::max(1.0, std::abs(t_))))
        throw NumericalError(fmt::format("odeint: step size underflow at t = {:.10g}", t_));
    }
    read();
  }

  const Vec& state() const override { return x_; }
  const Mat& tangents() const override { return V_; }
  double divergence_integral() const override { return z_[static_cast<std::size_t>(n_)]; }
  IntegratorStats stats() const override {
    IntegratorStats s;
    s.steps = steps_;
    s.rhs_evals = rhs_evals_;
    s.jac_evals = rhs_evals_;
    s.error_test_failures = failures_;
    return s;
  }

 private:
  void read() {
    x_ = Eigen::Map<const Vec>(z_.data(), n_);
    V_ = Eigen::Map<const Mat>(z_.data() + n_ + 1, n_, k_);
    if (!x_.allFinite() || !V_.allFinite())
      throw NumericalError(fmt::format("odeint: tangent flow not finite at t = {:.10g}", t_));
  }

  const Model& m_;
  int n_, k_;
  IntegratorOptions opts_;
  odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>> stepper_;
  State z_;
  Vec x_;
  Mat V_;
  double t_ = 0, dt_ = 0;
  long steps_ = 0, rhs_evals_ = 0, failures_ = 0;
};

}  // namespace

std::unique_ptr<TangentFlow> make_odeint_tangent_flow(const Model& m, int k,
                                                      const IntegratorOptions& o) {
  return std::make_unique<OdeintTangentFlow>(m, k, o);
}

}  // namespace stsp::detail
