#pragma once
// Private to the Lyapunov implementation: one re-orthonormalisation interval
// of the tangent flow, carried by either integrator family.
#include <memory>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp::detail {

class TangentFlow {
 public:
  virtual ~TangentFlow() = default;
  // Starts at (t0, x0) with tangent vectors V0 (dim x k) and the divergence
  // integral at zero.
  virtual void reset(double t0, ConstVecRef x0, const Mat& V0) = 0;
  // Integrates to t1 > time.
  virtual void advance(double t1) = 0;
  virtual const Vec& state() const = 0;
  virtual const Mat& tangents() const = 0;
  // ∫ tr J dt since the last reset.
  virtual double divergence_integral() const = 0;
  // Totals since construction (CVODE's own counters restart at each reset).
  virtual IntegratorStats stats() const = 0;
};

std::unique_ptr<TangentFlow> make_cvode_tangent_flow(const Model& m, int k,
                                                     const IntegratorOptions& o);
std::unique_ptr<TangentFlow> make_odeint_tangent_flow(const Model& m, int k,
                                                      const IntegratorOptions& o);

}  // namespace stsp::detail
