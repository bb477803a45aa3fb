// The CVODES carrier of the tangent flow: tangent vectors are forward
// sensitivities with respect to the initial state (S' = J S, analytic J, error
// controlled with the state), and the divergence integral is one extra state.
#include <fmt/format.h>

#include "tangent_flow.hpp"
#include "stsp/integrate/cvode_integrator.hpp"
#include "stsp/core/error.hpp"

namespace stsp::detail {

namespace {

// (x, q) with q' = tr J(x). The row ∂q'/∂x is left zero in the Jacobian: it
// needs second derivatives of f, and q feeds back into nothing, so the Newton
// iteration for x is unchanged, q converges one iteration later, and the
// sensitivity row of q stays exactly zero (it is never read).
class WithDivergenceIntegral final : public Model {
 public:
  explicit WithDivergenceIntegral(const Model& m) : m_(m), n_(m.dim()) {}
  std::string name() const override { return m_.name() + "+divergence-integral"; }
  int dim() const override { return n_ + 1; }
  std::vector<std::string> state_names() const override {
    auto s = m_.state_names();
    s.push_back("divergence_integral");
    return s;
  }
  Vec default_initial_state() const override {
    Vec x(n_ + 1);
    x << m_.default_initial_state(), 0.0;
    return x;
  }
  void rhs(double t, ConstVecRef x, VecRef f) const override {
    m_.rhs(t, x.head(n_), f.head(n_));
    f[n_] = m_.divergence(t, x.head(n_));
  }
  void jacobian(double t, ConstVecRef x, MatRef J) const override {
    J.setZero();
    m_.jacobian(t, x.head(n_), J.topLeftCorner(n_, n_));
  }
  std::vector<std::string> parameter_names() const override { return {}; }
  double parameter(const std::string& name) const override {
    throw InputError(fmt::format("no parameter '{}' in the divergence wrapper", name));
  }
  void set_parameter(const std::string& name, double) override { (void)parameter(name); }
  void parameter_derivative(const std::string& name, double, ConstVecRef, VecRef) const override {
    (void)parameter(name);
  }
  std::unique_ptr<Model> clone() const override {
    return std::make_unique<WithDivergenceIntegral>(m_);
  }

 private:
  const Model& m_;
  int n_;
};

class CvodeTangentFlow final : public TangentFlow {
 public:
  CvodeTangentFlow(const Model& m, int k, const IntegratorOptions& o)
      : n_(m.dim()), k_(k), wrapped_(m), integ_(wrapped_, o), z_(n_ + 1), S0_(n_ + 1, k) {
    integ_.enable_sensitivities(k);
  }

  void reset(double t0, ConstVecRef x0, const Mat& V0) override {
    add_stats();
    z_ << x0, 0.0;
    S0_.topRows(n_) = V0;
    S0_.row(n_).setZero();
    integ_.reset(t0, z_, S0_);
    read();
  }
  void advance(double t1) override {
    integ_.advance(t1);
    read();
  }
  const Vec& state() const override { return x_; }
  const Mat& tangents() const override { return V_; }
  double divergence_integral() const override { return q_; }
  IntegratorStats stats() const override {
    IntegratorStats s = done_, c = integ_.stats();
    s.steps += c.steps;
    s.rhs_evals += c.rhs_evals;
    s.jac_evals += c.jac_evals;
    s.error_test_failures += c.error_test_failures;
    return s;
  }

 private:
  void read() {
    x_ = integ_.state().head(n_);
    q_ = integ_.state()[n_];
    V_ = integ_.sensitivities().topRows(n_);
  }
  void add_stats() {
    const IntegratorStats c = integ_.stats();
    done_.steps += c.steps;
    done_.rhs_evals += c.rhs_evals;
    done_.jac_evals += c.jac_evals;
    done_.error_test_failures += c.error_test_failures;
  }

  int n_, k_;
  WithDivergenceIntegral wrapped_;
  CvodeIntegrator integ_;
  Vec z_, x_;
  Mat S0_, V_;
  double q_ = 0;
  IntegratorStats done_;
};

}  // namespace

std::unique_ptr<TangentFlow> make_cvode_tangent_flow(const Model& m, int k,
                                                     const IntegratorOptions& o) {
  return std::make_unique<CvodeTangentFlow>(m, k, o);
}

}  // namespace stsp::detail
