#pragma once
// CVODES behind the Integrator interface: BDF (default, analytic dense
// Jacobian, Newton) or Adams, root finding for events, and optional forward
// sensitivities S(t) = dx(t)/d(x0, p) with an analytic sensitivity right-hand
// side J S (+ df/dp), which is what shooting and Floquet analysis need.
#include <memory>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"

namespace stsp {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const Model& m, const IntegratorOptions& opts);
  ~CvodeIntegrator() override;

  void set_events(EventSpec events) override;
  void reset(double t0, ConstVecRef x0) override;
  AdvanceResult advance(double tout) override;
  AdvanceResult step() override;
  void dense(double t, VecRef out) const override;
  IntegratorStats stats() const override;

  // Tracks `columns` sensitivity vectors. The last parameters.size() columns
  // obey S' = J S + df/dp for the named model parameters, the others S' = J S.
  // error_control: the sensitivities take part in the error test (else the
  // step size follows the state alone), at tolerance_factor times the
  // state's rtol and atol. Takes effect at the next reset(t0, x0, S0).
  void enable_sensitivities(int columns, std::vector<std::string> parameters = {},
                            bool error_control = true, double tolerance_factor = 1.0);
  // Starts state and sensitivities afresh (S0 is dim x columns). Calling it at
  // the current time with new S0 is how re-orthonormalisation is done.
  void reset(double t0, ConstVecRef x0, const Mat& S0);
  // Sensitivities at time().
  const Mat& sensitivities() const { return S_; }
  int sensitivity_columns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Mat S_;
  AdvanceResult finish(int flag, double tret);
};

}  // namespace stsp
