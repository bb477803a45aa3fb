#pragma once
// One interface for the two integrator families of the toolkit: SUNDIALS
// CVODE(S) (BDF / Adams) and Boost.Odeint (Dormand-Prince 5, Rosenbrock 4;
// Runge-Kutta-Fehlberg 7(8) for variational flows).
// Analyses are written against Integrator so each result can be checked by
// recomputing it with the other family.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"

namespace stsp {

// Rosenbrock4 integrates states only (VariationalFlow refuses it); Rkf78,
// which has no dense output for output times and events, only variational
// flows (make_integrator refuses it).
enum class Method { Bdf, Adams, Dopri5, Rosenbrock4, Rkf78 };

// "bdf", "adams", "dopri5", "rosenbrock4", "rkf78"
Method parse_method(const std::string& name);
std::string method_name(Method m);
std::vector<std::string> method_names();
bool is_cvode(Method m);

// The linear solver of CVODE's Newton iteration. Dense: LU of I - gamma J
// with the analytic Jacobian, O(dim^3) per factorisation. Krylov: SPGMR with
// the product J v (the model's structured Jacobian, else rhs_tangent),
// preconditioned by the model's exact structured solve of (I - gamma J) where
// it has one, O(dim) per iteration. Auto: Krylov from kKrylovFromDim state
// components on models with a structured Jacobian, dense otherwise.
enum class LinearSolver { Auto, Dense, Krylov };
LinearSolver parse_linear_solver(const std::string& name);  // "auto", "dense", "krylov"
std::string linear_solver_name(LinearSolver s);
std::vector<std::string> linear_solver_names();
// Measured with bench/bench_network.cpp: the two cost the same near N = 10
// neurons (dim 30) for the network; the dense LU wins below, Krylov above.
inline constexpr int kKrylovFromDim = 24;
// Dense matrices beyond this dimension are refused (it takes 2 GB).
inline constexpr int kMaxDenseDim = 16'000;

struct IntegratorOptions {
  Method method = Method::Bdf;
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.0;        // 0: no limit
  long max_steps = 10'000'000;  // internal steps per advance() call
  LinearSolver linear_solver = LinearSolver::Auto;  // CVODE only
  void validate() const;        // throws InputError naming the bad option
};

// Auto resolved for model m: Dense or Krylov.
LinearSolver choose_linear_solver(const Model& m, LinearSolver requested);

// Event functions for root finding (e.g. a Poincaré section): a root is where
// a component of g(t, x) changes sign in the requested direction.
struct EventSpec {
  int count = 0;
  std::function<void(double t, ConstVecRef x, VecRef g)> g;
  std::vector<int> direction;  // per component: +1 rising, -1 falling, 0 both (empty: all 0)
};

struct AdvanceResult {
  double t = 0.0;
  bool event = false;       // stopped at an event root
  std::vector<int> fired;   // per event component: +1 rising root, -1 falling root, 0 none
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, error_test_failures = 0;
  long linear_iterations = 0;  // Krylov iterations (CVODE with LinearSolver::Krylov)
};

// The model must outlive the integrator.
class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Takes effect at the next reset().
  virtual void set_events(EventSpec events) = 0;
  virtual void reset(double t0, ConstVecRef x0) = 0;
  // Integrates towards tout, stopping early at an event root. Throws
  // NumericalError naming the failure and the time reached.
  virtual AdvanceResult advance(double tout) = 0;
  // One internal step of the method (time may pass any output time).
  virtual AdvanceResult step() = 0;
  // Interpolated state at t inside the last internal step.
  virtual void dense(double t, VecRef out) const = 0;
  virtual IntegratorStats stats() const = 0;

  double time() const { return t_; }
  const Vec& state() const { return x_; }
  const Model& model() const { return model_; }
  const IntegratorOptions& options() const { return opts_; }

 protected:
  Integrator(const Model& m, const IntegratorOptions& o) : model_(m), opts_(o) {
    opts_.validate();
  }
  const Model& model_;
  IntegratorOptions opts_;
  double t_ = 0.0;
  Vec x_;
};

std::unique_ptr<Integrator> make_integrator(const Model& m, const IntegratorOptions& opts);

// Samples of a trajectory: column k of `x` is the state at t[k].
struct Trajectory {
  std::vector<double> t;
  Mat x;
};

// States on the grid t0, t0 + dt, ..., up to t_end (t_end itself included).
Trajectory integrate_grid(const Model& m, ConstVecRef x0, double t0, double t_end, double dt,
                          const IntegratorOptions& opts);

}  // namespace stsp
