// The CVODES carrier of the variational flow: the tangent columns and the
// parameter column are forward sensitivities (S' = J S, + df/dp for the
// parameter, analytic), and the divergence integral is one extra state.
#include <fmt/format.h>

#include <map>
#include <utility>

#include "stsp/core/error.hpp"
#include "stsp/integrate/cvode_integrator.hpp"
#include "variational_carrier.hpp"

namespace stsp::detail {

namespace {

// (x, q) with q' = tr J(x). The row dq'/dx is left zero in the Jacobian: it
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
  // The model's own tangent product on the x rows (O(N) per column for the
  // network); the q row is zero, as in jacobian().
  double rhs_tangent(double t, ConstVecRef x, const Eigen::Ref<const Mat>& S, VecRef f,
                     MatRef dS) const override {
    const double div = m_.rhs_tangent(t, x.head(n_), S.topRows(n_), f.head(n_), dS.topRows(n_));
    f[n_] = div;
    dS.row(n_).setZero();
    return 0.0;
  }
  std::vector<std::string> parameter_names() const override { return m_.parameter_names(); }
  double parameter(const std::string& name) const override { return m_.parameter(name); }
  void set_parameter(const std::string& name, double) override {
    throw InputError(fmt::format("the divergence wrapper cannot set '{}'", name));
  }
  // dq'/dp is left zero for the same reason as dq'/dx.
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override {
    m_.parameter_derivative(name, t, x.head(n_), dfdp.head(n_));
    dfdp[n_] = 0.0;
  }
  std::unique_ptr<Model> clone() const override {
    return std::make_unique<WithDivergenceIntegral>(m_);
  }

 private:
  const Model& m_;
  int n_;
};

class CvodesCarrier final : public VariationalFlow::Carrier {
 public:
  CvodesCarrier(const Model& m, const VariationalFlowOptions& o)
      : m_(m), o_(o), n_(m.dim()) {
    if (o.divergence) wrapped_ = std::make_unique<WithDivergenceIntegral>(m);
  }

  void reset(double t0, ConstVecRef x0, const Mat& V0, bool with_p) override {
    k_ = static_cast<int>(V0.cols());
    with_parameter = with_p;
    use(k_ + (with_p ? 1 : 0));
    z_.resize(N());
    z_.head(n_) = x0;
    if (o_.divergence) z_[n_] = 0.0;
    S0_ = Mat::Zero(N(), cols_);
    if (k_ > 0) S0_.topLeftCorner(n_, k_) = V0;
    restart(t0);
  }

  void advance(double t1, std::vector<Mat>* factors) override {
    // CVODES cannot reset its sensitivities mid-step, so factors are cut at
    // fixed times, restarting the solver there (a few extra steps each).
    const int pieces = factors ? kFactors : 1;
    if (factors) factors->clear();
    const double t0 = t;
    for (int j = 1; j <= pieces; ++j) {
      if (j > 1) {
        z_ = current_->state();
        S0_ = current_->sensitivities();
        S0_.topLeftCorner(n_, k_).setIdentity();  // the parameter column is carried, not reset
        restart(t0 + (t1 - t0) * (j - 1) / pieces);
      }
      current_->advance(j == pieces ? t1 : t0 + (t1 - t0) * j / pieces);
      read();
      if (factors) factors->push_back(V);
    }
    if (factors) V = monodromy_from_segments(*factors);
  }

 private:
  static constexpr int kFactors = 16;

  int N() const { return n_ + (o_.divergence ? 1 : 0); }

  // One CVODES instance per column layout, so that alternating plain and
  // sensitivity runs (shooting) never rebuild the solver memory.
  void use(int cols) {
    cols_ = cols;
    auto& slot = solvers_[{cols, with_parameter}];
    if (!slot) {
      const Model& carried = wrapped_ ? static_cast<const Model&>(*wrapped_) : m_;
      slot = std::make_unique<CvodeIntegrator>(carried, o_.integrator);
      if (cols > 0)
        slot->enable_sensitivities(
            cols, with_parameter ? std::vector<std::string>{o_.parameter} : std::vector<std::string>{},
            o_.error_control != ErrorControl::State, o_.tangent_tolerance);
    }
    current_ = slot.get();
  }

  // CVodeReInit zeroes the solver's counters: they are banked first.
  void restart(double t0) {
    bank();
    if (cols_ > 0) current_->reset(t0, z_, S0_);
    else current_->reset(t0, z_);
    read();
  }

  void bank() {
    done_.steps += counted_.steps;
    done_.rhs_evals += counted_.rhs_evals;
    done_.jac_evals += counted_.jac_evals;
    done_.error_test_failures += counted_.error_test_failures;
    counted_ = {};
  }

  void read() {
    t = current_->time();
    x = current_->state().head(n_);
    q = o_.divergence ? current_->state()[n_] : 0.0;
    if (cols_ > 0) {
      const Mat& S = current_->sensitivities();
      V = S.topLeftCorner(n_, k_);
      if (with_parameter) s = S.col(k_).head(n_);
    } else {
      V.resize(n_, 0);
    }
    if (!with_parameter) s.resize(0);
    counted_ = current_->stats();
    totals = done_;
    totals.steps += counted_.steps;
    totals.rhs_evals += counted_.rhs_evals;
    totals.jac_evals += counted_.jac_evals;
    totals.error_test_failures += counted_.error_test_failures;
  }

  const Model& m_;
  VariationalFlowOptions o_;
  int n_, k_ = 0, cols_ = 0;
  std::unique_ptr<WithDivergenceIntegral> wrapped_;
  std::map<std::pair<int, bool>, std::unique_ptr<CvodeIntegrator>> solvers_;
  CvodeIntegrator* current_ = nullptr;
  Vec z_;
  Mat S0_;
  IntegratorStats done_, counted_;
};

}  // namespace

std::unique_ptr<VariationalFlow::Carrier> make_cvodes_carrier(const Model& m,
                                                              const VariationalFlowOptions& o) {
  return std::make_unique<CvodesCarrier>(m, o);
}

}  // namespace stsp::detail
