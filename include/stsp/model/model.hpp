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

// The Jacobian of a model at one state, held in a form that applies J and
// solves (I - gamma J) z = r in O(dim) operations. Implicit integrators solve
// such systems at every Newton iteration; for the N-neuron network a dense
// factorisation costs O(N^3) where the structure (3 x 3 blocks per neuron
// plus the rank-one inhibition sum) needs O(N).
class StructuredJacobian {
 public:
  virtual ~StructuredJacobian() = default;
  // Evaluates J at (t, x); later calls use this linearisation.
  virtual void linearise(double t, ConstVecRef x) = 0;
  // Jv = J v.
  virtual void apply(ConstVecRef v, VecRef Jv) const = 0;
  // z = (I - gamma J)^{-1} r (r and z may be the same vector). Returns false
  // when I - gamma J is singular to working precision. Re-factors only when
  // gamma or the linearisation changed, so calls at one gamma cost O(dim).
  virtual bool solve_shifted(double gamma, ConstVecRef r, VecRef z) = 0;
};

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

  // A structured form of the Jacobian for large systems, or nullptr when the
  // model has none (dense linear algebra is then the way).
  virtual std::unique_ptr<StructuredJacobian> structured_jacobian() const { return nullptr; }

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
