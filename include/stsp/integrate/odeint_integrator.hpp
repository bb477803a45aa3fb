#pragma once
// Boost.Odeint behind the Integrator interface: the toolkit's second,
// independent integrator family. Dopri5 (explicit, dense output) for
// non-stiff work, Rosenbrock4 (linearly implicit, analytic Jacobian) for
// stiff work. Events are located on the dense output by bracketing.
#include <limits>
#include <memory>

#include "stsp/integrate/integrator.hpp"

namespace stsp {

namespace detail {
struct OdeintStepper;  // type-erased odeint dense-output stepper
}

class OdeintIntegrator final : public Integrator {
 public:
  OdeintIntegrator(const Model& m, const IntegratorOptions& opts);
  ~OdeintIntegrator() override;

  void set_events(EventSpec events) override;
  void reset(double t0, ConstVecRef x0) override;
  AdvanceResult advance(double tout) override;
  AdvanceResult step() override;
  void dense(double t, VecRef out) const override;
  IntegratorStats stats() const override;

 private:
  std::unique_ptr<detail::OdeintStepper> stepper_;
  EventSpec events_, pending_events_;
  bool initialised_ = false;
  double step_begin_ = 0, step_end_ = 0;  // the last internal step
  double search_from_ = 0;                // events before this time are known
  Vec g_left_, g_right_, g_tmp_, x_tmp_;  // g_left_: event values at search_from_
  // The search's states the stepper interpolated, kept so that none is
  // computed twice (with rkf78 each is a step): x_tmp_ at tmp_t_ after a
  // search that found no root (NaN otherwise), and the bracket's right end.
  double tmp_t_ = std::numeric_limits<double>::quiet_NaN();
  Vec x_hi_;
  long steps_ = 0;

  // Searches (search_from_, b] for the first event root; on success moves
  // time() and state() there.
  bool find_event(double b, AdvanceResult& r);
};

}  // namespace stsp
