#include "stsp/integrate/odeint_integrator.hpp"

#include <boost/numeric/odeint.hpp>
#include <algorithm>
#include <limits>
#include <array>
#include <type_traits>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "stsp/core/error.hpp"
#include "finite.hpp"
#include "odeint_warnings.hpp"
#include "sparse_rk.hpp"

namespace stsp {

namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

struct detail::OdeintStepper {
  virtual ~OdeintStepper() = default;
  virtual void initialize(double t0, ConstVecRef x0, double dt0) = 0;
  virtual std::pair<double, double> do_step() = 0;
  virtual void calc_state(double t, VecRef out) = 0;
  virtual void current_state(VecRef out) const = 0;
  virtual long rhs_evals() const = 0;
  virtual long jac_evals() const { return 0; }
  // calc_state costs a step of its own (no interpolant): event roots are
  // then found by safeguarded regula falsi, in a few evaluations rather
  // than the fifty halvings of bisection.
  virtual bool costly_states() const { return false; }
};

namespace {

// Counts evaluations and turns non-finite derivatives into an error, since
// odeint, unlike CVODE, has no recovery protocol for them.
struct Counter {
  long rhs = 0, jac = 0;
};

[[noreturn]] void throw_non_finite(double t) {
  throw NumericalError(fmt::format("odeint: non-finite derivative at t = {:.10g}", t));
}

// Inlined where it is called, so that a std::array state's length is known
// to the loop.
inline void check_finite(const double* f, std::size_t n, double t) {
  if (!detail::all_finite(f, n)) throw_non_finite(t);
}

// State is std::vector<double>, or a std::array for the three-neuron
// network, so that odeint's loops run over a compile-time length.
template <class State>
class Dopri5 final : public detail::OdeintStepper {
 public:
  Dopri5(const Model& m, const IntegratorOptions& o)
      : model_(m), n_(m.dim()),
        stepper_(odeint::make_dense_output(o.atol, o.rtol,
                                           o.max_step > 0 ? o.max_step : 0.0,
                                           odeint::runge_kutta_dopri5<State>())),
        tmp_(make_state(n_)) {}

  void initialize(double t0, ConstVecRef x0, double dt0) override {
    State s{};
    if constexpr (std::is_same_v<State, std::vector<double>>) s.resize(static_cast<std::size_t>(n_));
    std::copy(x0.data(), x0.data() + n_, s.begin());
    stepper_.initialize(s, t0, dt0);
  }
  std::pair<double, double> do_step() override {
    auto f = [this](const State& x, State& dx, double t) {
      ++count_.rhs;
      Eigen::Map<Vec> out(dx.data(), n_);
      model_.rhs(t, Eigen::Map<const Vec>(x.data(), n_), out);
      check_finite(dx.data(), dx.size(), t);
    };
    return stepper_.do_step(f);
  }
  void calc_state(double t, VecRef out) override {
    stepper_.calc_state(t, tmp_);
    out = Eigen::Map<const Vec>(tmp_.data(), n_);
  }
  void current_state(VecRef out) const override {
    out = Eigen::Map<const Vec>(stepper_.current_state().data(), n_);
  }
  long rhs_evals() const override { return count_.rhs; }

 private:
  const Model& model_;
  int n_;
  odeint::dense_output_runge_kutta<
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>
      stepper_;
  State tmp_;
  Counter count_;

  static State make_state(int n) {
    State s{};
    if constexpr (std::is_same_v<State, std::vector<double>>) s.resize(static_cast<std::size_t>(n));
    return s;
  }
};

STSP_ODEINT_WARNINGS_OFF  // odeint's RKF78 (see odeint_warnings.hpp)

// Runge-Kutta-Fehlberg 7(8) (with its tableau's zero weights skipped, see
// sparse_rk.hpp), controlled on the state. It has no dense
// output: the state at a time t inside the last step [t0, t1] is one
// RKF78 step from the state at t0 of length t - t0, as accurate as the
// accepted step, for 13 right-hand sides. At tight tolerances its steps are
// so much longer than Dopri5's that a run with a handful of such states
// (events, a few output times a step) costs half: C1 over 6.6 s at rtol
// 1e-9, 272 steps and 4095 right-hand sides against Dopri5's 1036 and 6619.
template <class State>
class Rkf78 final : public detail::OdeintStepper {
 public:
  Rkf78(const Model& m, const IntegratorOptions& o)
      : model_(m), n_(m.dim()),
        stepper_(odeint::make_controlled(o.atol, o.rtol, o.max_step > 0 ? o.max_step : 0.0,
                                         detail::SparseRkf78<State>())),
        x_(make_state(n_)), x0_(make_state(n_)), tmp_(make_state(n_)) {}

  void initialize(double t0, ConstVecRef x0, double dt0) override {
    std::copy(x0.data(), x0.data() + n_, x_.begin());
    x0_ = x_;
    t_ = t0_ = t0;
    dt_ = dt0;
  }
  std::pair<double, double> do_step() override {
    auto f = system();
    x0_ = x_;
    t0_ = t_;
    while (true) {
      odeint::controlled_step_result r;
      try {
        r = stepper_.try_step(f, x_, t_, dt_);
      } catch (const odeint::step_adjustment_error& e) {
        throw NumericalError(fmt::format("rkf78: {}", e.what()));
      }
      if (r == odeint::success) return {t0_, t_};
      if (!(dt_ > 1e-14 * std::max(1.0, std::abs(t_))))
        throw NumericalError(fmt::format("rkf78: step size collapsed to {:.3g} at t = {:.10g}",
                                         dt_, t_));
    }
  }
  void calc_state(double t, VecRef out) override {
    if (t == t_) {
      current_state(out);
      return;
    }
    if (t == t0_) {
      out = Eigen::Map<const Vec>(x0_.data(), n_);
      return;
    }
    single_.do_step(system(), x0_, t0_, tmp_, t - t0_);
    out = Eigen::Map<const Vec>(tmp_.data(), n_);
  }
  void current_state(VecRef out) const override { out = Eigen::Map<const Vec>(x_.data(), n_); }
  long rhs_evals() const override { return count_.rhs; }
  bool costly_states() const override { return true; }

 private:
  auto system() {
    return [this](const State& x, State& dx, double t) {
      ++count_.rhs;
      Eigen::Map<Vec> out(dx.data(), n_);
      model_.rhs(t, Eigen::Map<const Vec>(x.data(), n_), out);
      check_finite(dx.data(), dx.size(), t);
    };
  }
  static State make_state(int n) {
    State s{};
    if constexpr (std::is_same_v<State, std::vector<double>>) s.resize(static_cast<std::size_t>(n));
    return s;
  }

  const Model& model_;
  int n_;
  odeint::controlled_runge_kutta<detail::SparseRkf78<State>> stepper_;
  detail::SparseRkf78<State> single_;
  State x_, x0_, tmp_;  // the state now, at the last step's start, scratch
  double t_ = 0, t0_ = 0, dt_ = 0;
  Counter count_;
};

class Rosenbrock4 final : public detail::OdeintStepper {
 public:
  using State = ublas::vector<double>;
  using Matrix = ublas::matrix<double>;
  Rosenbrock4(const Model& m, const IntegratorOptions& o)
      : model_(m), n_(m.dim()),
        stepper_(odeint::make_dense_output(o.atol, o.rtol,
                                           o.max_step > 0 ? o.max_step : 0.0,
                                           odeint::rosenbrock4<double>())),
        tmp_(n_), J_(n_, n_) {}

  void initialize(double t0, ConstVecRef x0, double dt0) override {
    State s(n_);
    for (int i = 0; i < n_; ++i) s[i] = x0[i];
    stepper_.initialize(s, t0, dt0);
  }
  std::pair<double, double> do_step() override {
    auto f = [this](const State& x, State& dx, double t) {
      ++count_.rhs;
      Eigen::Map<Vec> out(&dx[0], n_);
      model_.rhs(t, Eigen::Map<const Vec>(&x[0], n_), out);
      check_finite(&dx[0], static_cast<std::size_t>(n_), t);
    };
    auto jac = [this](const State& x, Matrix& Jout, double t, State& dfdt) {
      ++count_.jac;
      model_.jacobian(t, Eigen::Map<const Vec>(&x[0], n_), J_);
      for (int i = 0; i < n_; ++i) {
        dfdt[i] = 0.0;  // every model of the toolkit is autonomous
        for (int j = 0; j < n_; ++j) Jout(i, j) = J_(i, j);
      }
    };
    return stepper_.do_step(std::make_pair(f, jac));
  }
  void calc_state(double t, VecRef out) override {
    stepper_.calc_state(t, tmp_);
    for (int i = 0; i < n_; ++i) out[i] = tmp_[i];
  }
  void current_state(VecRef out) const override {
    const State& s = stepper_.current_state();
    for (int i = 0; i < n_; ++i) out[i] = s[i];
  }
  long rhs_evals() const override { return count_.rhs; }
  long jac_evals() const override { return count_.jac; }

 private:
  const Model& model_;
  int n_;
  odeint::rosenbrock4_dense_output<odeint::rosenbrock4_controller<odeint::rosenbrock4<double>>>
      stepper_;
  State tmp_;
  Mat J_;
  Counter count_;
};

}  // namespace

OdeintIntegrator::OdeintIntegrator(const Model& m, const IntegratorOptions& opts)
    : Integrator(m, opts) {
  if (opts_.method == Method::Dopri5) {
    if (m.dim() == 9) stepper_ = std::make_unique<Dopri5<std::array<double, 9>>>(m, opts_);
    else stepper_ = std::make_unique<Dopri5<std::vector<double>>>(m, opts_);
  } else if (opts_.method == Method::Rosenbrock4) {
    if (m.dim() > kMaxDenseDim)
      throw InputError(fmt::format(
          "rosenbrock4 needs a dense Jacobian; dimension {} exceeds the limit of {} (use bdf)",
          m.dim(), kMaxDenseDim));
    stepper_ = std::make_unique<Rosenbrock4>(m, opts_);
  } else if (opts_.method == Method::Rkf78) {
    if (m.dim() == 9) stepper_ = std::make_unique<Rkf78<std::array<double, 9>>>(m, opts_);
    else stepper_ = std::make_unique<Rkf78<std::vector<double>>>(m, opts_);
  } else {
    throw InputError(fmt::format("method '{}' is not an odeint method", method_name(opts_.method)));
  }
  x_ = Vec::Zero(m.dim());
  x_tmp_ = x_;
}

STSP_ODEINT_WARNINGS_ON

OdeintIntegrator::~OdeintIntegrator() = default;

void OdeintIntegrator::set_events(EventSpec events) {
  if (events.count < 0 || (events.count > 0 && !events.g))
    throw InputError("event specification needs a function for each of its components");
  pending_events_ = std::move(events);
}

void OdeintIntegrator::reset(double t0, ConstVecRef x0) {
  model_.check_state(x0, "initial state");
  events_ = pending_events_;
  events_.direction.resize(events_.count, 0);
  // A small first step; the controller grows it within a few steps.
  stepper_->initialize(t0, x0, 1e-6 * std::max(1.0, std::abs(t0)));
  t_ = step_begin_ = step_end_ = search_from_ = t0;
  x_ = x0;
  steps_ = 0;
  g_left_.resize(events_.count);
  g_right_.resize(events_.count);
  g_tmp_.resize(events_.count);
  if (events_.count) events_.g(t_, x_, g_left_);
  initialised_ = true;
}

bool OdeintIntegrator::find_event(double b, AdvanceResult& r) {
  tmp_t_ = std::numeric_limits<double>::quiet_NaN();
  if (events_.count == 0 || b <= search_from_) return false;
  // Most searches end at the step's end, where the stepper holds the state
  // itself: no interpolation, no allocation, once per step.
  Vec& gb = g_right_;
  if (b == step_end_) {
    stepper_->current_state(x_tmp_);
  } else {
    stepper_->calc_state(b, x_tmp_);
    tmp_t_ = b;
  }
  events_.g(b, x_tmp_, gb);
  auto crosses = [&](int k, double ga, double gbk) {
    const int dir = events_.direction[k];
    const bool rising = ga < 0 && gbk >= 0, falling = ga > 0 && gbk <= 0;
    return (rising && dir >= 0) || (falling && dir <= 0);
  };
  // Bracket [lo, hi] holding the earliest crossing; shrink it until its
  // width is at the level of round-off in t: by bisection, or, where a state
  // costs a step (costly_states), by regula falsi on the first crossing
  // event with the Illinois halving, a bisection after any step that did not
  // halve the bracket. Regula falsi closes in from one side: its point ends
  // within round-off of that end, so it is kept tol/2 inside the bracket,
  // where it closes the bracket on the root (rejected there, it left the
  // rest to bisection: some 27 states per root on the tests' circle, not 7).
  double lo = search_from_, hi = b;
  bool any = false;
  for (int k = 0; k < events_.count; ++k) any = any || crosses(k, g_left_[k], gb[k]);
  if (!any) {
    search_from_ = b;
    g_left_ = gb;
    return false;
  }
  Vec glo = g_left_, ghi = gb;
  // The state reported at hi is the stepper's interpolation there, as a
  // plain output's; at the step's end x_tmp_ holds the step's own state
  // instead (it may differ by an ulp), interpolated anew if hi stays there.
  bool have_hi = b != step_end_;
  if (have_hi) x_hi_ = x_tmp_;
  const double tol = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(b));
  const bool falsi = stepper_->costly_states();
  int k0 = -1;                       // the event regula falsi follows
  double flo = 0, fhi = 0;           // its values at lo and hi, Illinois-scaled
  int moved = 0;                     // the end the last step moved: -1 lo, +1 hi
  bool bisect = false;               // the next step bisects
  auto follow = [&] {
    k0 = 0;
    while (k0 < events_.count && !crosses(k0, glo[k0], ghi[k0])) ++k0;
    if (k0 < events_.count) {
      flo = glo[k0];
      fhi = ghi[k0];
    }
    moved = 0;
  };
  if (falsi) follow();
  while (hi - lo > tol) {
    double mid = 0.5 * (lo + hi);
    if (falsi && !bisect && k0 < events_.count) {
      const double s = lo + (hi - lo) * (flo / (flo - fhi));
      if (std::isfinite(s)) mid = std::clamp(s, lo + 0.5 * tol, hi - 0.5 * tol);
    }
    if (mid <= lo || mid >= hi) break;
    const double width = hi - lo;
    stepper_->calc_state(mid, x_tmp_);
    events_.g(mid, x_tmp_, g_tmp_);
    bool left = false;
    for (int k = 0; k < events_.count; ++k) left = left || crosses(k, glo[k], g_tmp_[k]);
    if (left) {
      hi = mid;
      ghi = g_tmp_;
      x_hi_ = x_tmp_;
      have_hi = true;
    } else {
      lo = mid;
      glo = g_tmp_;
    }
    if (falsi) {
      if (k0 < events_.count && crosses(k0, glo[k0], ghi[k0])) {
        // Illinois: an end kept twice in a row has its value halved, so
        // that both ends close in.
        if (left) {
          fhi = ghi[k0];
          if (moved == 1) flo *= 0.5;
        } else {
          flo = glo[k0];
          if (moved == -1) fhi *= 0.5;
        }
        moved = left ? 1 : -1;
      } else {
        follow();  // another event crosses first
      }
      bisect = !bisect && hi - lo > 0.5 * width;
    }
  }
  // Report the right end of the bracket: there g already has its new sign, so
  // the next search does not find the same crossing again.
  r.event = true;
  r.fired.assign(events_.count, 0);
  for (int k = 0; k < events_.count; ++k)
    if (crosses(k, glo[k], ghi[k])) r.fired[k] = ghi[k] >= glo[k] ? 1 : -1;
  if (have_hi) x_ = x_hi_;
  else stepper_->calc_state(hi, x_);
  t_ = r.t = search_from_ = hi;
  g_left_ = ghi;
  return true;
}

AdvanceResult OdeintIntegrator::advance(double tout) {
  if (!initialised_) throw InputError("integrator used before reset()");
  if (!std::isfinite(tout)) throw InputError(fmt::format("output time {} is not finite", tout));
  if (tout < t_)
    throw InputError(fmt::format("odeint integrates forward only: tout = {} < t = {}", tout, t_));
  AdvanceResult r;
  long taken = 0;
  while (true) {
    if (find_event(std::min(step_end_, tout), r)) return r;
    if (tout <= step_end_) {
      if (tout > t_) {
        if (tmp_t_ == tout) x_ = x_tmp_;  // the event search's state at tout
        else stepper_->calc_state(tout, x_);
        t_ = tout;
      }
      r.t = t_;
      return r;
    }
    if (++taken > opts_.max_steps)
      throw NumericalError(fmt::format("odeint: more than {} steps before t = {:.10g}, at t = {:.10g}",
                                       opts_.max_steps, tout, step_end_));
    std::tie(step_begin_, step_end_) = stepper_->do_step();
    ++steps_;
    if (!(step_end_ > step_begin_))
      throw NumericalError(fmt::format("odeint: step size underflow at t = {:.10g}", step_begin_));
  }
}

AdvanceResult OdeintIntegrator::step() {
  if (!initialised_) throw InputError("integrator used before reset()");
  AdvanceResult r;
  if (step_end_ <= t_) {
    std::tie(step_begin_, step_end_) = stepper_->do_step();
    ++steps_;
  }
  if (find_event(step_end_, r)) return r;
  stepper_->current_state(x_);
  t_ = r.t = step_end_;
  return r;
}

void OdeintIntegrator::dense(double t, VecRef out) const {
  if (t < step_begin_ || t > step_end_)
    throw InputError(fmt::format("dense output at t = {:.10g} outside the last step [{:.10g}, {:.10g}]",
                                 t, step_begin_, step_end_));
  stepper_->calc_state(t, out);
}

IntegratorStats OdeintIntegrator::stats() const {
  IntegratorStats st;
  st.steps = steps_;
  st.rhs_evals = stepper_->rhs_evals();
  st.jac_evals = stepper_->jac_evals();
  return st;
}

}  // namespace stsp
