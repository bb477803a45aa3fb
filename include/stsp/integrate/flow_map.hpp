#pragma once
// The flow map of an autonomous model and its derivatives with respect to
// the start and a parameter: the building block of shooting and Floquet
// analysis.
#include <memory>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

// φ(x0, τ) of an autonomous model with dφ/dx0 and, when a parameter is named,
// dφ/dp. Bdf / Adams use CVODES forward sensitivities (error-controlled);
// Dopri5 integrates the variational equations with Boost.Odeint, the step
// size controlled by the state alone. Rosenbrock4 is not offered (it would
// need the Hessian).
class FlowMap {
 public:
  FlowMap(const Model& m, const IntegratorOptions& opts, std::string parameter = "");
  ~FlowMap();
  FlowMap(const FlowMap&) = delete;
  FlowMap& operator=(const FlowMap&) = delete;

  // out = φ(x0, tau); dx0 (n x n) and dp (n) are filled when non-null; dp
  // needs the parameter named at construction. factors, when non-null,
  // receives dx0 as a product F_K ... F_1 (F_1 first in the vector) of
  // propagators over short stretches of the trajectory, each started from
  // the identity: each is well-conditioned, so directions contracted far
  // below the round-off of dx0 itself stay resolved (see periodic_eigenvalues).
  // Dopri5 cuts a factor every few steps at no extra integration cost; CVODES
  // restarts its sensitivities at fixed times. Throws NumericalError.
  void evaluate(ConstVecRef x0, double tau, VecRef out, Mat* dx0 = nullptr, Vec* dp = nullptr,
                std::vector<Mat>* factors = nullptr);
  const std::string& parameter() const { return parameter_; }
  const Model& model() const { return model_; }
  long steps() const { return steps_; }  // internal steps taken so far, all calls

  struct Backend;  // CVODES or Dopri5, defined in src/orbit_flow.cpp

 private:
  const Model& model_;
  std::string parameter_;
  std::unique_ptr<Backend> backend_;
  long steps_ = 0;
};

// Product of the segment Jacobians, last segment leftmost: the monodromy
// matrix of the orbit through the first segment start.
Mat monodromy_from_segments(const std::vector<Mat>& segment_jacobians);

}  // namespace stsp
