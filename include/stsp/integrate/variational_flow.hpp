#pragma once
// The variational flow of an autonomous model: the state together with what
// shooting, Floquet analysis and Lyapunov spectra need to know about its
// neighbours,
//   x' = f(x),          x(t0) = x0                 (the state, dim)
//   V' = J(x) V,        V(t0) = V0                 (k tangent columns, dim x k)
//   s' = J(x) s + df/dp, s(t0) = 0                 (optional parameter column, dim)
//   q' = tr J(x),       q(t0) = 0                  (optional divergence integral)
// with J = df/dx from Model::rhs_tangent. V0 = I gives V(t) = dφ/dx0 (the
// monodromy after one period), s(t) = dφ/dp; V re-orthonormalised between
// advances (a reset at the end point) gives Lyapunov exponents, q their
// Liouville check.
//
// Two carriers, chosen by the integrator method:
//   bdf, adams  CVODES: V and s are forward sensitivities with the analytic
//               sensitivity right-hand side; q is one more state.
//   dopri5      Boost.Odeint's Dormand-Prince 5(4) on the augmented vector
//   rkf78       (x, V, s, q), or its Runge-Kutta-Fehlberg 7(8) (shooting's
//               default), each step landing exactly on the end of advance().
// rosenbrock4 is refused: its augmented Jacobian needs second derivatives of f.
//
// Typical use (the monodromy of a cycle of period T through x0):
//   VariationalFlow flow(model, VariationalFlowOptions(opts));
//   flow.reset(0.0, x0, Mat::Identity(n, n));
//   flow.advance(T);
//   const Mat& M = flow.tangents();
#include <memory>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

// What the integrator's error test looks at.
enum class ErrorControl {
  // x alone: V, s and q ride along on the steps the state chooses (CVODES:
  // sensitivity error control off). The accuracy of the derivatives is then
  // checked where it matters: the trivial Floquet multiplier, the Liouville
  // sum, the comparison of the two carriers in the tests.
  State,
  // x, V, s and q together (CVODES: sensitivities in the error test), the
  // derivatives at VariationalFlowOptions::tangent_tolerance times the
  // state's tolerances.
  StateAndTangents,
  // As StateAndTangents, but with Dopri5 or RKF78 each tangent entry is measured
  // against the largest entry of its column, not against its own size
  // (CVODES: as StateAndTangents). What a Lyapunov spectrum needs is each
  // column's direction and length to a relative accuracy; an entry near zero
  // of a column of length 1 then no longer holds the step to the absolute
  // tolerance. C1, 1000 s, rtol 1e-8, Dopri5 with tangents at 20x: 220k ->
  // 173k steps.
  StateAndTangentColumns,
};
// "state", "state+tangents", "state+columns"
std::string error_control_name(ErrorControl e);
ErrorControl parse_error_control(const std::string& name);  // throws InputError

struct VariationalFlowOptions {
  VariationalFlowOptions() = default;
  explicit VariationalFlowOptions(IntegratorOptions i, ErrorControl e = ErrorControl::State)
      : integrator(i), error_control(e) {}

  IntegratorOptions integrator;  // bdf, adams (CVODES), dopri5 or rkf78 (Boost.Odeint)
  std::string parameter;         // p of the column s; "" for none
  bool divergence = false;       // carry q = ∫ tr J dt
  ErrorControl error_control = ErrorControl::State;
  // With StateAndTangents: V, s and q pass the error test at this multiple
  // of integrator.rtol and atol (>= 1; 1: as strictly as the state).
  double tangent_tolerance = 1.0;
  // Dopri5, RKF78: the first trial step [s]; 0: a hundredth of the span of the
  // first advance(). The controller corrects it within a few steps.
  double first_step = 0.0;
  // Dopri5, RKF78: reset() keeps the step size learned so far instead of
  // starting again from first_step: for restarts on one trajectory (a
  // Lyapunov spectrum re-orthonormalises every interval). The step after a
  // reset is at most the controller's proposal after the first step that
  // followed the previous reset (new tangent vectors fail the step learned
  // at the end of an interval). CVODES always restarts its multistep
  // method, so it pays for every reset.
  bool keep_step_size = false;
  void validate() const;  // throws InputError naming the bad option
};

// The model must outlive the flow. Not copyable (it owns solver memory).
class VariationalFlow {
 public:
  // Throws InputError for bad options or an unknown parameter name.
  VariationalFlow(const Model& m, VariationalFlowOptions options);
  ~VariationalFlow();
  VariationalFlow(const VariationalFlow&) = delete;
  VariationalFlow& operator=(const VariationalFlow&) = delete;

  // Starts the flow at (t0, x0) with tangent columns V0; s and q start at 0.
  // Inputs: t0 [s]; x0 (dim), finite; V0 (dim x k, k >= 0; k = 0 integrates
  //   the state alone); with_parameter: also carry s (needs options.parameter).
  // Throws InputError for a bad x0 or V0, or a parameter column without a
  // parameter name.
  void reset(double t0, ConstVecRef x0, const Mat& V0, bool with_parameter = false);

  // Integrates from time() to t1 > time().
  // Outputs: state(), tangents(), parameter_column(), divergence_integral()
  //   at t1. factors (optional, needs k = dim): cleared, then F_1 .. F_K
  //   (dim x dim) with tangents() = F_K ... F_1, F_1 = Φ(t_1, t0) V(t0) and
  //   every later F_j = Φ(t_j, t_{j-1}) started from the identity. Each
  //   factor is well-conditioned, so directions contracted far below the
  //   round-off of the product stay resolved (see periodic_eigenvalues).
  //   Dopri5 cuts a factor every max(16, dim) steps at no extra cost;
  //   CVODES restarts at 16 equal times (a few extra steps each).
  // Throws NumericalError: non-finite derivative or result, step-size
  // collapse, more than integrator.max_steps steps in this call.
  void advance(double t1, std::vector<Mat>* factors = nullptr);

  double time() const;
  const Vec& state() const;             // x(time()), dim
  const Mat& tangents() const;          // V(time()), dim x k
  const Vec& parameter_column() const;  // s(time()) = dx/dp, dim (empty without it)
  double divergence_integral() const;   // q(time()) since the last reset
  // Totals since construction: steps accepted, right-hand sides evaluated
  // (Dopri5: augmented ones), Jacobians, error-test failures.
  IntegratorStats stats() const;
  const Model& model() const { return model_; }
  const VariationalFlowOptions& options() const { return options_; }

  struct Carrier;  // CVODES or Dopri5, in src/integrate/

 private:
  const Model& model_;
  VariationalFlowOptions options_;
  std::unique_ptr<Carrier> carrier_;
};

// The product F_K ... F_1 (F_1 first in the vector): the monodromy from its
// factors or from the Jacobians of consecutive shooting segments.
// Throws InputError for an empty list.
Mat monodromy_from_segments(const std::vector<Mat>& factors);

}  // namespace stsp
