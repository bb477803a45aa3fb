// The explicit Runge-Kutta carrier of the variational flow: Boost.Odeint's
// Dormand-Prince 5(4) or Runge-Kutta-Fehlberg 7(8) on z = (x, vec V, s, q).
// An explicit method needs no Jacobian of the augmented system (which would
// take second derivatives of f), and, unlike a multistep method, loses
// nothing when the tangent vectors are replaced: the step size carries over.
// RKF78 takes 13 stages a step where Dopri5 takes 6, but at shooting's
// tolerances its steps are so much longer that a period costs half: C1 at
// rtol 1e-10, 252 steps and 3692 right-hand sides against Dopri5's 1146 and
// 7219, and 16 monodromy factors instead of 72 for the periodic QR.
#include <boost/numeric/odeint.hpp>
#include <algorithm>
#include <array>
#include <type_traits>
#include <variant>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "stsp/core/error.hpp"
#include "finite.hpp"
#include "odeint_warnings.hpp"
#include "sparse_rk.hpp"
#include "state_error.hpp"
#include "variational_carrier.hpp"

namespace stsp::detail {

namespace {

namespace odeint = boost::numeric::odeint;

STSP_ODEINT_WARNINGS_OFF  // odeint's RKF78 (see odeint_warnings.hpp)

template <class State>
using Dopri5Rk = odeint::runge_kutta_dopri5<State>;
// RKF78 with the zero weights of its tableau skipped (sparse_rk.hpp).
template <class State>
using Rkf78Rk = SparseRkf78<State>;

// The augmented state z and its stepper. The three-neuron network and the
// three-dimensional reference flows (Lorenz, Rössler) with their full
// tangent space (shooting; Lyapunov spectra add the divergence) have a
// fixed-size z, so odeint's loops run over compile-time lengths.
template <template <class> class Rk, class State>
struct Engine {
  using Controlled = odeint::controlled_runge_kutta<Rk<State>, StateErrorChecker,
                                                    odeint::default_step_adjuster<double, double>>;
  // Dopri5 keeps the derivative at the end of its last step (first same as
  // last); RKF78 evaluates it afresh at every step.
  static constexpr bool kFsal = std::is_same_v<Rk<State>, Dopri5Rk<State>>;
  Engine(std::size_t size, const Controlled& controlled) : stepper(controlled) {
    if constexpr (std::is_same_v<State, std::vector<double>>) z.assign(size, 0.0);
    else z.fill(0.0);
  }
  // After z changed under the stepper: a stored derivative is stale.
  void restart() {
    if constexpr (kFsal) stepper.reset();
  }
  State z;
  Controlled stepper;
};

constexpr std::size_t kThreeNeuronTangents = 9 + 9 * 9;
constexpr std::size_t kThreeDimTangents = 3 + 3 * 3;
template <template <class> class R>
struct Family {
  template <class State>
  using engine = Engine<R, State>;
};

using Engines = std::variant<Engine<Dopri5Rk, std::vector<double>>,
                             Engine<Dopri5Rk, std::array<double, kThreeNeuronTangents>>,
                             Engine<Dopri5Rk, std::array<double, kThreeNeuronTangents + 1>>,
                             Engine<Dopri5Rk, std::array<double, kThreeDimTangents>>,
                             Engine<Dopri5Rk, std::array<double, kThreeDimTangents + 1>>,
                             Engine<Rkf78Rk, std::vector<double>>,
                             Engine<Rkf78Rk, std::array<double, kThreeNeuronTangents>>,
                             Engine<Rkf78Rk, std::array<double, kThreeNeuronTangents + 1>>,
                             Engine<Rkf78Rk, std::array<double, kThreeDimTangents>>,
                             Engine<Rkf78Rk, std::array<double, kThreeDimTangents + 1>>>;

class RungeKuttaCarrier final : public VariationalFlow::Carrier {
 public:
  RungeKuttaCarrier(const Model& m, const VariationalFlowOptions& o)
      : m_(m), o_(o), n_(m.dim()), dfdp_(n_) {}

  void reset(double t0, ConstVecRef x0, const Mat& V0, bool with_p) override {
    k_ = static_cast<int>(V0.cols());
    with_parameter = with_p;
    cols_ = k_ + (with_p ? 1 : 0);
    const std::size_t size = static_cast<std::size_t>(n_ + n_ * cols_ + (o_.divergence ? 1 : 0));
    // odeint sizes its work vectors once, on the first step: a new layout
    // needs a new stepper.
    if (!engine_ || size != size_) {
      const std::size_t n = static_cast<std::size_t>(n_);
      const std::size_t derivatives = o_.error_control == ErrorControl::State ? 0 : size - n;
      const StateErrorChecker checker(
          o_.integrator.atol, o_.integrator.rtol, n, derivatives, o_.tangent_tolerance,
          o_.error_control == ErrorControl::StateAndTangentColumns);
      const odeint::default_step_adjuster<double, double> adjuster(o_.integrator.max_step);
      auto make = [&](auto rk, auto tag) {
        using E = typename decltype(rk)::template engine<typename decltype(tag)::type>;
        engine_.emplace(std::in_place_type<E>, size, typename E::Controlled(checker, adjuster));
      };
      // The fixed sizes: shooting (x, V) and the full Lyapunov spectrum
      // (x, V, divergence) of the three-neuron network and of the
      // three-dimensional reference flows.
      auto make_sized = [&](auto family) {
        using Array = std::array<double, kThreeNeuronTangents>;
        using ArrayDiv = std::array<double, kThreeNeuronTangents + 1>;
        using Array3 = std::array<double, kThreeDimTangents>;
        using Array3Div = std::array<double, kThreeDimTangents + 1>;
        if (size == kThreeNeuronTangents) make(family, std::type_identity<Array>{});
        else if (size == kThreeNeuronTangents + 1) make(family, std::type_identity<ArrayDiv>{});
        else if (size == kThreeDimTangents && n_ == 3) make(family, std::type_identity<Array3>{});
        else if (size == kThreeDimTangents + 1 && n_ == 3)
          make(family, std::type_identity<Array3Div>{});
        else make(family, std::type_identity<std::vector<double>>{});
      };
      if (o_.integrator.method == Method::Rkf78) make_sized(Family<Rkf78Rk>{});
      else make_sized(Family<Dopri5Rk>{});
      size_ = size;
      dt_ = dt_restart_ = 0;  // learned on another system
    }
    std::visit(
        [&](auto& e) {
          std::fill(e.z.begin(), e.z.end(), 0.0);
          Eigen::Map<Vec>(e.z.data(), n_) = x0;
          if (k_ > 0) Eigen::Map<Mat>(e.z.data() + n_, n_, k_) = V0;
          e.restart();
        },
        *engine_);
    t = t0;
    if (!o_.keep_step_size) dt_ = 0;  // chosen by the next advance
    else if (dt_restart_ > 0) dt_ = std::min(dt_, dt_restart_);
    restarted_ = true;
    read();
  }

  void advance(double t1, std::vector<Mat>* factors) override {
    std::visit([&](auto& e) { advance_engine(e, t1, factors); }, *engine_);
  }

 private:
  static constexpr int kStepsPerFactor = 16;

  template <class E>
  void advance_engine(E& e, double t1, std::vector<Mat>* factors) {
    using State = decltype(e.z);
    auto sys = [this](const State& z, State& dz, double tt) { rhs(z.data(), dz.data(), tt); };
    if (dt_ <= 0) dt_ = o_.first_step > 0 ? o_.first_step : (t1 - t) / 100.0;
    if (factors) factors->clear();
    Eigen::Map<Mat> Vz(e.z.data() + n_, n_, k_);
    // A factor every few steps: short enough that no tangent direction is
    // contracted past round-off relative to another within one factor.
    const int block = std::max(kStepsPerFactor, n_);
    int in_block = 0;
    long taken = 0;
    while (t < t1) {
      // Land on t1 exactly; a truncated step leaves the step size the
      // controller has learned as it was (its proposal, grown from a short
      // step's small error, would overstate it).
      const bool last = dt_ >= t1 - t;
      double h = last ? t1 - t : dt_;
      odeint::controlled_step_result r;
      try {
        r = e.stepper.try_step(sys, e.z, t, h);
      } catch (const odeint::step_adjustment_error& err) {
        throw NumericalError(fmt::format("{}: {}", method_name(o_.integrator.method), err.what()));
      }
      if (r == odeint::success) {
        ++totals.steps;
        if (last) t = t1;  // no round-off drift past the end
        if (!last) {
          dt_ = h;
          if (restarted_) dt_restart_ = h;
        }
        restarted_ = false;
        if (factors && ++in_block == block && t < t1) {
          factors->push_back(Vz);
          Vz.setIdentity();
          e.restart();  // a stored derivative belongs to the old tangents
          in_block = 0;
        }
      } else {
        ++totals.error_test_failures;
        dt_ = h;
      }
      if (++taken > o_.integrator.max_steps)
        throw NumericalError(fmt::format("{}: more than {} steps before t = {:.10g}, at t = {:.10g}",
                                         method_name(o_.integrator.method),
                                         o_.integrator.max_steps, t1, t));
      if (!(dt_ > 1e-14 * std::max(1.0, std::abs(t))))
        throw NumericalError(
            fmt::format("{}: step size collapsed to {:.3g} at t = {:.10g}",
                        method_name(o_.integrator.method), dt_, t));
    }
    read();
    if (factors) {
      factors->push_back(V);
      V = monodromy_from_segments(*factors);
    }
  }

  void rhs(const double* z, double* dz, double tt) {
    ++totals.rhs_evals;
    Eigen::Map<const Vec> xz(z, n_);
    Eigen::Map<Vec> f(dz, n_);
    double div = 0;
    if (cols_ > 0) {
      ++totals.jac_evals;
      // The model's tangent product: for the network O(N) per column, where
      // the Jacobian itself is more than half zeros.
      Eigen::Map<Mat> dS(dz + n_, n_, cols_);
      div = m_.rhs_tangent(tt, xz, Eigen::Map<const Mat>(z + n_, n_, cols_), f, dS);
      if (with_parameter) {
        m_.parameter_derivative(o_.parameter, tt, xz, dfdp_);
        dS.col(cols_ - 1) += dfdp_;
      }
    } else {
      m_.rhs(tt, xz, f);
      if (o_.divergence) div = m_.divergence(tt, xz);
    }
    if (o_.divergence) dz[size_ - 1] = div;
    if (!all_finite(dz, static_cast<std::size_t>(n_)))
      throw NumericalError(fmt::format("{}: non-finite derivative at t = {:.10g}",
                                       method_name(o_.integrator.method), tt));
  }

  void read() {
    std::visit(
        [&](const auto& e) {
          const double* z = e.z.data();
          x = Eigen::Map<const Vec>(z, n_);
          V = Eigen::Map<const Mat>(z + n_, n_, k_);
          if (with_parameter) s = Eigen::Map<const Vec>(z + n_ + n_ * k_, n_);
          else s.resize(0);
          q = o_.divergence ? z[size_ - 1] : 0.0;
        },
        *engine_);
  }

  const Model& m_;
  VariationalFlowOptions o_;
  int n_, k_ = 0, cols_ = 0;
  Vec dfdp_;
  std::optional<Engines> engine_;
  std::size_t size_ = 0;  // of z
  double dt_ = 0;
  // With keep_step_size: the controller's proposal after the first step that
  // followed a reset. New tangent vectors (a QR's orthonormal columns) hold
  // the strongly contracting directions at full size again, where at the end
  // of the last interval they had shrunk below the absolute tolerance and no
  // longer limited the step: the step learned there fails its error test.
  double dt_restart_ = 0;
  bool restarted_ = false;
};

STSP_ODEINT_WARNINGS_ON

}  // namespace

std::unique_ptr<VariationalFlow::Carrier> make_runge_kutta_carrier(
    const Model& m, const VariationalFlowOptions& o) {
  return std::make_unique<RungeKuttaCarrier>(m, o);
}

}  // namespace stsp::detail
