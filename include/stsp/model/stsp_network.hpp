#pragma once
// The N-neuron network with Tsodyks-Markram short-term synaptic plasticity of
// MODEL.md. State layout: x_0..x_{N-1}, u_0..u_{N-1}, phi_0..phi_{N-1}.
#include <string>
#include <vector>

#include "stsp/core/limits.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct StspParameters {
  int n = 3;             // number of neurons (2 .. limits::kMaxNeurons)
  double gamma = 20.0;   // membrane relaxation rate Γ [1/s]
  double a = 0.4;        // sigmoid slope
  double w0 = 190.0;     // excitatory weight from the position sensor
  double z0 = 600.0;     // all-to-all inhibitory weight
  double umax = 1.0;     // maximal Ca level U_max (>= 1)
  double tu = 0.3;       // Ca relaxation time T_u [s]
  double tphi = 0.6;     // vesicle relaxation time T_φ [s]
  double p = 0.5;        // target-range factor
  double r = 0.25;       // rod half length R [m]
  bool static_synapses = false;  // u φ ≡ 1 (no STSP)
  bool operator==(const StspParameters&) const = default;

  // Throws InputError naming the first bad value.
  void validate() const;
  static std::vector<std::string> names();  // the continuable parameters
  double get(const std::string& name) const;
  void set(const std::string& name, double value);  // validates
};

// Logistic firing rate y(x) = 1 / (1 + exp(-a x)), evaluated without overflow.
double firing_rate(double a, double x);

// Shared right-hand side of both couplings: `drive_i` is the excitatory input
// w0 (x_i^a + pR) / (2pR), which the isolated network replaces by w0 y(x_i).
class StspNetworkCore {
 public:
  explicit StspNetworkCore(const StspParameters& p);
  const StspParameters& params() const { return p_; }
  StspParameters& mutable_params() { return p_; }
  int n() const { return p_.n; }
  int dim() const { return 3 * p_.n; }

  // Target positions x^t_i = pR (2 y(x_i) - 1).
  void targets(ConstVecRef state, VecRef xt) const;

 protected:
  StspParameters p_;
};

// Isolated network (x^a = x^t): a closed autonomous ODE on R^{3N}.
class IsolatedNetwork final : public Model, public StspNetworkCore {
 public:
  explicit IsolatedNetwork(const StspParameters& p = {});

  std::string name() const override { return "stsp"; }
  int dim() const override { return StspNetworkCore::dim(); }
  std::vector<std::string> state_names() const override;
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  // O(N) per column: inhibition couples each neuron to all others only
  // through one sum, so J S never forms the (mostly zero) 3N x 3N Jacobian.
  double rhs_tangent(double t, ConstVecRef x, const Eigen::Ref<const Mat>& S, VecRef f,
                     MatRef dS) const override;
  // J = blockdiag(B_i) - z0 e_x w^T: a 3 x 3 block per neuron (x_i, u_i,
  // phi_i) and the rank-one inhibition sum, so (I - gamma J) is solved by
  // the Sherman-Morrison formula in O(N).
  std::unique_ptr<StructuredJacobian> structured_jacobian() const override;
  std::vector<std::string> parameter_names() const override;
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  double divergence(double t, ConstVecRef x) const override;
  std::vector<std::string> observable_names() const override;  // y_i, x^t_i
  void observables(ConstVecRef x, VecRef out) const override;
  int units() const override { return p_.n; }
  std::unique_ptr<Model> clone() const override;
};

// Open network: the sensed weight positions x^a are an input (the robot).
class OpenNetwork final : public StspNetworkCore {
 public:
  explicit OpenNetwork(const StspParameters& p = {});
  Vec default_initial_state() const;
  // d state / dt given the sensed positions xa (size N).
  void rhs(ConstVecRef state, ConstVecRef xa, VecRef f) const;
  // The same, and the firing rates y(x_i) of `state` (size N) on the way:
  // the robot's targets are made of them.
  void rhs(ConstVecRef state, ConstVecRef xa, VecRef f, VecRef rates) const;
  // One classical RK4 step of length h with xa held over it, from
  // k1 = rhs(state, xa): the robot's controller step. Bit for bit the
  // step composed of rhs() calls and vector sums, at a fraction of the cost.
  void rk4_step(VecRef state, ConstVecRef xa, ConstVecRef k1, double h) const;
  // d f / d state (3N x 3N); d f / d xa is diagonal in the x-rows with entry
  // w0 / (2pR), returned by input_gain().
  void jacobian(ConstVecRef state, MatRef J) const;
  double input_gain() const { return p_.w0 / (2.0 * p_.p * p_.r); }
};

}  // namespace stsp
