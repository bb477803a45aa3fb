#include "second_variation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "../integrate/state_error.hpp"
#include "stsp/core/error.hpp"

namespace stsp::detail {

namespace {

namespace odeint = boost::numeric::odeint;

using State = std::vector<double>;
// The error norm over the first n components only (no derivatives in the
// test): the variations ride along on the steps the state chooses, as in
// VariationalFlow, so the orbit is integrated on the same steps as the
// shooting residual's.
using Stepper = odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>,
                                               StateErrorChecker,
                                               odeint::default_step_adjuster<double, double>>;

// Layout of the augmented state: x | Φ | s | Y | η_1 .. η_k (column-major
// blocks), so that [Φ, s, Y, η_1, ..] is one n x ((k + 1)(n + 2) + k) block.
// Every product with J goes through the model's tangent product (for the
// network O(N) per column, where forming J and multiplying densely was half
// the run).
class Rhs {
 public:
  Rhs(const Model& m, std::string p, std::string q, int k)
      : m_(m), p_(std::move(p)), q_(std::move(q)), n_(m.dim()), k_(k), Bp_(n_, n_ + 2),
        Bm_(n_, n_ + 2), fp_(n_), fq_(n_), a_(n_), b_(n_), xs_(n_), fs_(n_) {}
  int columns() const { return (k_ + 1) * (n_ + 2) + k_; }
  int size() const { return n_ + n_ * columns(); }
  int y_offset() const { return n_ + n_ * (n_ + 2); }
  int eta_offset(int j) const { return y_offset() + n_ * k_ + j * n_ * (n_ + 2); }

  void operator()(const State& zs, State& dzs, double t) {
    const int n = n_;
    const double* z = zs.data();
    double* dz = dzs.data();
    Eigen::Map<const Vec> x(z, n);
    Eigen::Map<const Mat> all(z + n, n, columns());  // [Φ, s, Y, η..]
    Eigen::Map<const Mat> Xi(z + n, n, n + 2);       // [Φ, s]
    Eigen::Map<Vec> dx(dz, n);
    Eigen::Map<Mat> dall(dz + n, n, columns());

    m_.rhs_tangent(t, x, all, dx, dall);
    if (!dx.allFinite())
      throw NumericalError(fmt::format("second variation: non-finite derivative at t = {:.10g}", t));
    m_.parameter_derivative(p_, t, x, fp_);
    m_.parameter_derivative(q_, t, x, fq_);
    dall.col(n) += fp_;
    dall.col(n + 1) += fq_;

    for (int j = 0; j < k_; ++j) {
      Eigen::Map<const Vec> y(z + y_offset() + j * n, n);
      Eigen::Map<Mat> deta(dz + eta_offset(j), n, n + 2);
      // Central differences in the direction of y, at the step that is
      // rounding-optimal for a first difference, scaled by the state.
      const double ny = y.lpNorm<Eigen::Infinity>();
      if (ny == 0) continue;
      const double h = 6e-6 * std::max(1.0, x.lpNorm<Eigen::Infinity>());
      const double scale = ny / (2 * h);
      xs_ = x + (h / ny) * y;
      m_.rhs_tangent(t, xs_, Xi, fs_, Bp_);
      m_.parameter_derivative(p_, t, xs_, a_);
      m_.parameter_derivative(q_, t, xs_, b_);
      xs_ = x - (h / ny) * y;
      m_.rhs_tangent(t, xs_, Xi, fs_, Bm_);
      m_.parameter_derivative(p_, t, xs_, fp_);
      m_.parameter_derivative(q_, t, xs_, fq_);
      deta += scale * (Bp_ - Bm_);  // B(y) [Φ, s]
      deta.col(n) += scale * (a_ - fp_);
      deta.col(n + 1) += scale * (b_ - fq_);
    }
  }

 private:
  const Model& m_;
  std::string p_, q_;
  int n_, k_;
  Mat Bp_, Bm_;
  Vec fp_, fq_, a_, b_, xs_, fs_;
};

SecondVariations integrate(const Model& m, const std::string& p, const std::string& q,
                           ConstVecRef x0, double T, const Mat& V, const IntegratorOptions& io) {
  const int n = m.dim();
  const int k = static_cast<int>(V.cols());
  Rhs rhs(m, p, q, k);
  State z(static_cast<std::size_t>(rhs.size()), 0.0);
  Eigen::Map<Vec>(z.data(), n) = x0;
  Eigen::Map<Mat>(z.data() + n, n, n).setIdentity();
  Eigen::Map<Mat>(z.data() + rhs.y_offset(), n, k) = V;

  Stepper stepper(StateErrorChecker(io.atol, io.rtol, static_cast<std::size_t>(n), 0, 1.0, false),
                  odeint::default_step_adjuster<double, double>(io.max_step));
  auto sys = [&rhs](const State& zz, State& dzz, double tt) { rhs(zz, dzz, tt); };
  // The same first step and landing rule as VariationalFlow's Dopri5 carrier.
  double t = 0, dt = T / 100.0;
  long taken = 0;
  while (t < T) {
    const bool last = dt >= T - t;
    double h = last ? T - t : dt;
    odeint::controlled_step_result r;
    try {
      r = stepper.try_step(sys, z, t, h);
    } catch (const odeint::step_adjustment_error& err) {
      throw NumericalError(fmt::format("second variation: {}", err.what()));
    }
    if (r == odeint::success) {
      if (last) t = T;
      if (!last || h > dt) dt = h;
    } else {
      dt = h;
    }
    if (++taken > io.max_steps)
      throw NumericalError(fmt::format("second variation: more than {} steps, at t = {:.10g}",
                                       io.max_steps, t));
    if (!(dt > 1e-14 * std::max(1.0, std::abs(t))))
      throw NumericalError(
          fmt::format("second variation: step size collapsed to {:.3g} at t = {:.10g}", dt, t));
  }
  SecondVariations sv;
  const double* zz = z.data();
  sv.phi = Eigen::Map<const Vec>(zz, n);
  sv.M = Eigen::Map<const Mat>(zz + n, n, n);
  sv.S = Eigen::Map<const Mat>(zz + n + n * n, n, 2);
  sv.Y = Eigen::Map<const Mat>(zz + rhs.y_offset(), n, k);
  for (int j = 0; j < k; ++j) sv.H.emplace_back(Eigen::Map<const Mat>(zz + rhs.eta_offset(j), n, n + 2));
  return sv;
}

}  // namespace

SecondVariation second_variation(const Model& m, const std::string& p, const std::string& q,
                                 ConstVecRef x0, double T, ConstVecRef v,
                                 const IntegratorOptions& io) {
  SecondVariations all = integrate(m, p, q, x0, T, Mat(v), io);
  SecondVariation sv;
  sv.phi = std::move(all.phi);
  sv.M = std::move(all.M);
  sv.S = std::move(all.S);
  sv.y = all.Y.col(0);
  sv.H = std::move(all.H[0]);
  return sv;
}

SecondVariations second_variations(const Model& m, const std::string& p, const std::string& q,
                                   ConstVecRef x0, double T, const Mat& V,
                                   const IntegratorOptions& io) {
  return integrate(m, p, q, x0, T, V, io);
}

}  // namespace stsp::detail
