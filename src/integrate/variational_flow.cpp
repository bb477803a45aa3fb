// The variational flow: argument checks in front of the two carriers.
#include "stsp/integrate/variational_flow.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "variational_carrier.hpp"

namespace stsp {

std::string error_control_name(ErrorControl e) {
  switch (e) {
    case ErrorControl::State: return "state";
    case ErrorControl::StateAndTangents: return "state+tangents";
    case ErrorControl::StateAndTangentColumns: return "state+columns";
  }
  return "?";
}

ErrorControl parse_error_control(const std::string& name) {
  for (ErrorControl e : {ErrorControl::State, ErrorControl::StateAndTangents,
                         ErrorControl::StateAndTangentColumns})
    if (name == error_control_name(e)) return e;
  throw InputError(fmt::format(
      "unknown error control '{}' (known: state, state+tangents, state+columns)", name));
}

void VariationalFlowOptions::validate() const {
  integrator.validate();
  if (integrator.method == Method::Rosenbrock4)
    throw InputError(
        "integrator 'rosenbrock4' cannot carry tangent vectors (its augmented Jacobian needs "
        "second derivatives); use bdf, adams, dopri5 or rkf78");
  if (!(tangent_tolerance >= 1 && std::isfinite(tangent_tolerance)))
    throw InputError(fmt::format("tangent tolerance factor {} must be a finite number >= 1",
                                 tangent_tolerance));
  if (!(first_step >= 0 && std::isfinite(first_step)))
    throw InputError(fmt::format("first step {} must be a finite time >= 0 s", first_step));
}

VariationalFlow::VariationalFlow(const Model& m, VariationalFlowOptions options)
    : model_(m), options_(std::move(options)) {
  options_.validate();
  if (!options_.parameter.empty()) (void)m.parameter(options_.parameter);  // rejects unknown names
  carrier_ = is_cvode(options_.integrator.method) ? detail::make_cvodes_carrier(m, options_)
                                                  : detail::make_runge_kutta_carrier(m, options_);
}

VariationalFlow::~VariationalFlow() = default;

void VariationalFlow::reset(double t0, ConstVecRef x0, const Mat& V0, bool with_parameter) {
  model_.check_state(x0, "variational-flow start");
  if (!std::isfinite(t0)) throw InputError(fmt::format("start time {} is not finite", t0));
  if (V0.rows() != model_.dim() && V0.cols() > 0)
    throw InputError(fmt::format("tangent columns must have {} rows, not {}", model_.dim(),
                                 V0.rows()));
  if (!V0.allFinite()) throw InputError("initial tangent columns are not finite");
  if (with_parameter && options_.parameter.empty())
    throw InputError("variational flow: d/dp requested but no parameter was named");
  carrier_->reset(t0, x0, V0, with_parameter);
}

void VariationalFlow::advance(double t1, std::vector<Mat>* factors) {
  if (carrier_->x.size() == 0) throw InputError("variational flow advanced before reset()");
  if (!(std::isfinite(t1) && t1 > carrier_->t))
    throw NumericalError(fmt::format(
        "variational flow asked to advance from t = {:.10g} to t = {} (must be later)",
        carrier_->t, t1));
  if (factors && carrier_->V.cols() != model_.dim())
    throw InputError(fmt::format("monodromy factors need {} tangent columns, not {}",
                                 model_.dim(), carrier_->V.cols()));
  carrier_->advance(t1, factors);
  const Carrier& c = *carrier_;
  if (!c.x.allFinite() || !c.V.allFinite() || !c.s.allFinite() || !std::isfinite(c.q))
    throw NumericalError(fmt::format("variational flow: not finite at t = {:.10g}", c.t));
}

double VariationalFlow::time() const { return carrier_->t; }
const Vec& VariationalFlow::state() const { return carrier_->x; }
const Mat& VariationalFlow::tangents() const { return carrier_->V; }
const Vec& VariationalFlow::parameter_column() const { return carrier_->s; }
double VariationalFlow::divergence_integral() const { return carrier_->q; }
IntegratorStats VariationalFlow::stats() const { return carrier_->totals; }

Mat monodromy_from_segments(const std::vector<Mat>& segs) {
  if (segs.empty()) throw InputError("monodromy needs at least one segment");
  Mat M = segs.front();
  for (std::size_t k = 1; k < segs.size(); ++k) M = segs[k] * M;
  return M;
}

}  // namespace stsp
