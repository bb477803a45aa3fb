#pragma once
// The one interface every dynamical system of the toolkit implements, so that
// integrators and analysis tools are written once and validated on reference
// systems with known answers before they are trusted on the STSP network.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace stsp {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using ConstVecRef = Eigen::Ref<const Vec>;
using VecRef = Eigen::Ref<Vec>;
using MatRef = Eigen::Ref<Mat>;

class Model {
 public:
  virtual ~Model() = default;

  virtual std::string name() const = 0;
  virtual int dim() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  virtual Vec default_initial_state() const = 0;

  // f(t, x). Must not allocate: it sits in every integrator's inner loop.
  virtual void rhs(double t, ConstVecRef x, VecRef f) const = 0;
  // Analytic df/dx, dim x dim, column-major (Eigen default).
  virtual void jacobian(double t, ConstVecRef x, MatRef J) const = 0;

  // Named parameters, for continuation and the command line.
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual double parameter(const std::string& name) const = 0;
  // Validates the new value and throws InputError naming it if it is bad.
  virtual void set_parameter(const std::string& name, double value) = 0;
  // Analytic df/dp for one named parameter.
  virtual void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                                    VecRef dfdp) const = 0;

  // The variational right-hand side: f = f(t, x) and dS = J(t, x) S for the
  // columns of S (dim x k); returns tr J (the divergence), which comes free.
  // Shooting, Floquet analysis, Lyapunov spectra and sensitivities spend
  // most of their time here, so models with a sparse Jacobian override it;
  // the default forms J (allocation-free up to dim 16).
  virtual double rhs_tangent(double t, ConstVecRef x, const Eigen::Ref<const Mat>& S, VecRef f,
                             MatRef dS) const;

  // Trace of the Jacobian (phase-space divergence); overridden where cheaper.
  virtual double divergence(double t, ConstVecRef x) const;

  // Extra named quantities derived from the state (e.g. firing rates), written
  // next to the state by `stsp simulate`.
  virtual std::vector<std::string> observable_names() const { return {}; }
  virtual void observables(ConstVecRef /*x*/, VecRef /*out*/) const {}

  // Number of identical units permuted by the model's symmetry (0 = none) and
  // the number of state variables per unit; state index of variable v of unit
  // i is v * units() + i. Analysis tools use it to classify symmetric orbits.
  virtual int units() const { return 0; }

  // Throws InputError when x has the wrong size or non-finite entries.
  void check_state(ConstVecRef x, const std::string& what) const;

  virtual std::unique_ptr<Model> clone() const = 0;
};

// Central finite-difference Jacobian, used by tests to check analytic ones.
Mat finite_difference_jacobian(const Model& m, double t, ConstVecRef x, double rel_step = 1e-6);
Vec finite_difference_parameter_derivative(const Model& m, const std::string& p, double t,
                                           ConstVecRef x, double rel_step = 1e-6);

}  // namespace stsp
