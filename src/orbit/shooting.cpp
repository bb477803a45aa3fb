// Single and multiple shooting for periodic orbits, solved with Ceres on the
// analytic shooting Jacobian.
#include <ceres/ceres.h>

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/orbit/shooting.hpp"

namespace stsp {

namespace {

// The explicit methods' derivatives ride on the steps the state chooses (their accuracy
// shows in the trivial multiplier); CVODES keeps its sensitivities in the
// error test, so that it is the stricter reference the tests compare with.
VariationalFlowOptions shooting_flow(const IntegratorOptions& opts, std::string parameter) {
  VariationalFlowOptions o;
  o.integrator = opts;
  o.parameter = std::move(parameter);
  o.error_control = is_cvode(opts.method) ? ErrorControl::StateAndTangents : ErrorControl::State;
  return o;
}

}  // namespace

ShootingProblem::ShootingProblem(const Model& m, int segments, const IntegratorOptions& opts,
                                 std::string parameter)
    : model_(m), n_(m.dim()), m_(segments), flow_(m, shooting_flow(opts, std::move(parameter))),
      f_(n_), identity_(Mat::Identity(n_, n_)) {
  if (segments < 1) throw InputError(fmt::format("shooting segments = {} must be >= 1", segments));
  anchor_ = Vec::Zero(n_);
  normal_ = Vec::Unit(n_, 0);
}

void ShootingProblem::set_phase_anchor(ConstVecRef point, ConstVecRef normal) {
  model_.check_state(point, "phase anchor point");
  const double len = normal.norm();
  if (normal.size() != n_ || !std::isfinite(len) || len == 0)
    throw InputError("phase anchor normal must be a finite non-zero vector of the state size");
  anchor_ = point;
  normal_ = normal / len;
}

Vec ShootingProblem::pack(const Mat& states, double period) const {
  if (states.rows() != n_ || states.cols() != m_)
    throw InputError(fmt::format("shooting guess must be {} x {}", n_, m_));
  Vec z(size());
  for (int k = 0; k < m_; ++k) z.segment(k * n_, n_) = states.col(k);
  z[size() - 1] = period;
  return z;
}

Mat ShootingProblem::states(ConstVecRef z) const {
  Mat s(n_, m_);
  for (int k = 0; k < m_; ++k) s.col(k) = z.segment(k * n_, n_);
  return s;
}

void ShootingProblem::evaluate(ConstVecRef z, VecRef r, Mat* jac, Vec* dr_dp,
                               std::vector<Mat>* segment_jacobians,
                               std::vector<Mat>* monodromy_factors) {
  const int n = n_, m = m_, N = size();
  const double tau = z[N - 1] / m;
  const bool want_seg = jac || segment_jacobians || monodromy_factors;
  if (jac) jac->setZero(N, N);
  if (dr_dp) dr_dp->setZero(N);
  if (segment_jacobians) segment_jacobians->assign(m, Mat());
  if (monodromy_factors) monodromy_factors->clear();
  std::vector<Mat> pieces;
  const Mat none(n, 0);
  for (int k = 0; k < m; ++k) {
    const int next = (k + 1) % m;
    flow_.reset(0.0, z.segment(k * n, n), want_seg || dr_dp ? identity_ : none, dr_dp != nullptr);
    flow_.advance(tau, monodromy_factors ? &pieces : nullptr);
    if (monodromy_factors)
      monodromy_factors->insert(monodromy_factors->end(), pieces.begin(), pieces.end());
    const Vec& end = flow_.state();
    r.segment(k * n, n) = end - z.segment(next * n, n);
    if (jac) {
      jac->block(k * n, k * n, n, n) += flow_.tangents();
      jac->block(k * n, next * n, n, n) -= identity_;
      model_.rhs(0.0, end, f_);
      jac->block(k * n, N - 1, n, 1) = f_ / m;
    }
    if (segment_jacobians) (*segment_jacobians)[k] = flow_.tangents();
    if (dr_dp) dr_dp->segment(k * n, n) = flow_.parameter_column();
  }
  r[N - 1] = normal_.dot(z.head(n) - anchor_);
  if (jac) jac->block(N - 1, 0, 1, n) = normal_.transpose();
}

void ShootingOptions::validate() const {
  if (segments < 1 || segments > 1000)
    throw InputError(fmt::format("shooting segments = {} must lie in 1..1000", segments));
  integrator.validate();
  if (!(std::isfinite(tolerance) && tolerance > 0))
    throw InputError(fmt::format("shooting tolerance = {} must be > 0", tolerance));
  if (max_iterations < 1)
    throw InputError(fmt::format("shooting max iterations = {} must be >= 1", max_iterations));
  if (!(max_period_change > 0))
    throw InputError(fmt::format("max period change = {} must be > 0", max_period_change));
  if (!(min_speed >= 0)) throw InputError(fmt::format("min speed = {} must be >= 0", min_speed));
}

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Ceres asks for the residual at a trial point and, if the step is accepted,
// for the Jacobian at the same point. Near convergence almost every step is
// accepted, so the Jacobian is computed with the residual (one integration
// with sensitivities instead of two integrations) and kept for that call.
class ShootingCost final : public ceres::CostFunction {
 public:
  ShootingCost(ShootingProblem& p, double t_min, double t_max, bool with_parameter)
      : p_(p), t_min_(t_min), t_max_(t_max), with_parameter_(with_parameter), r_(p.size()),
        J_(p.size(), p.size()) {
    set_num_residuals(p.size());
    mutable_parameter_block_sizes()->push_back(p.size());
  }

  bool Evaluate(double const* const* params, double* residuals,
                double** jacobians) const override {
    Eigen::Map<const Vec> z(params[0], p_.size());
    if (!(z[p_.size() - 1] > t_min_ && z[p_.size() - 1] < t_max_)) return false;
    if (!(cached_ && z == z_)) {
      try {
        p_.evaluate(z, r_, &J_, with_parameter_ ? &drdp_ : nullptr, &segments_, &factors_);
      } catch (const NumericalError& e) {
        last_error_ = e.what();
        cached_ = false;
        return false;
      }
      z_ = z;
      cached_ = true;
      ++evaluations_;
    }
    Eigen::Map<Vec>(residuals, p_.size()) = r_;
    if (jacobians && jacobians[0]) Eigen::Map<RowMat>(jacobians[0], p_.size(), p_.size()) = J_;
    return true;
  }

  bool cached_at(ConstVecRef z) const { return cached_ && z == z_; }
  const Vec& residual() const { return r_; }
  const Mat& jacobian() const { return J_; }
  const Vec& dr_dp() const { return drdp_; }
  const std::vector<Mat>& segment_jacobians() const { return segments_; }
  const std::vector<Mat>& monodromy_factors() const { return factors_; }
  int evaluations() const { return evaluations_; }
  const std::string& last_error() const { return last_error_; }

 private:
  ShootingProblem& p_;
  double t_min_, t_max_;
  bool with_parameter_;
  mutable Vec z_, r_, drdp_;
  mutable Mat J_;
  mutable std::vector<Mat> segments_, factors_;
  mutable bool cached_ = false;
  mutable int evaluations_ = 0;
  mutable std::string last_error_;
};

// Ceres' own tolerances are relative; the orbit is converged when the
// residual itself is small, which this callback tests after every iteration.
class ResidualTest final : public ceres::IterationCallback {
 public:
  explicit ResidualTest(double bound) : bound_(bound) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return std::sqrt(2.0 * s.cost) <= bound_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                             : ceres::SOLVER_CONTINUE;
  }

 private:
  double bound_;
};

}  // namespace

ShootingResult shoot(const Model& m, const Mat& states, double period, ConstVecRef anchor_point,
                     ConstVecRef anchor_normal, const ShootingOptions& o) {
  o.validate();
  if (!(std::isfinite(period) && period > 0))
    throw InputError(fmt::format("period guess {} must be > 0", period));
  if (states.cols() != o.segments)
    throw InputError(fmt::format("{} segment guesses given for {} segments", states.cols(),
                                 o.segments));
  ShootingProblem prob(m, o.segments, o.integrator, o.parameter);
  prob.set_phase_anchor(anchor_point, anchor_normal);
  Vec z = prob.pack(states, period);

  const double lo = period / (1.0 + o.max_period_change), hi = period * (1.0 + o.max_period_change);
  // The cost function rejects periods far outside the allowed band, so a
  // wild trial step cannot start an arbitrarily long integration.
  auto* cost = new ShootingCost(prob, 0.5 * lo, 2.0 * hi, !o.parameter.empty());
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(cost, nullptr, z.data());

  ShootingResult res;
  res.tolerance_used = o.tolerance * (1.0 + states.col(0).lpNorm<Eigen::Infinity>());
  ResidualTest test(res.tolerance_used);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-15;
  so.initial_trust_region_radius = 1e8;  // start close to Gauss-Newton
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.callbacks.push_back(&test);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  res.termination = ceres::TerminationTypeToString(summary.termination_type);
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.states = prob.states(z);
  res.period = prob.period(z);
  res.anchor_point = prob.anchor_point();
  res.anchor_normal = prob.anchor_normal();
  res.residual_norm = std::sqrt(2.0 * summary.final_cost);
  res.evaluations = cost->evaluations();
  auto finish = [&](std::string why) {
    res.steps = prob.flow().stats().steps;
    res.message = std::move(why);
    return res;
  };
  if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
    const std::string detail = cost->last_error().empty() ? summary.message : cost->last_error();
    return finish(fmt::format("shooting failed: {}", detail));
  }
  if (res.residual_norm > res.tolerance_used)
    return finish(fmt::format("no convergence: residual {:.3g} > tolerance {:.3g} after {} "
                              "iterations (Ceres: {}: {})",
                              res.residual_norm, res.tolerance_used, res.iterations,
                              res.termination, summary.message));
  if (res.period < lo || res.period > hi)
    return finish(fmt::format("period ran away: {:.6g} from the guess {:.6g}", res.period, period));

  // The monodromy (and the parameter tangent) at the final point, usually
  // left in the cost function's cache by the last accepted step.
  std::vector<Mat> segs;
  Vec r(prob.size()), drdp;
  Mat J;
  if (cost->cached_at(z)) {
    r = cost->residual();
    J = cost->jacobian();
    drdp = cost->dr_dp();
    segs = cost->segment_jacobians();
    res.monodromy_factors = cost->monodromy_factors();
  } else {
    try {
      prob.evaluate(z, r, &J, o.parameter.empty() ? nullptr : &drdp, &segs,
                    &res.monodromy_factors);
    } catch (const NumericalError& e) {
      return finish(fmt::format("monodromy evaluation failed: {}", e.what()));
    }
    ++res.evaluations;
  }
  res.residual_norm = r.norm();
  res.monodromy = monodromy_from_segments(segs);
  if (!o.parameter.empty()) {
    const Vec dz = -J.fullPivLu().solve(drdp);
    res.dperiod_dparam = dz[prob.size() - 1];
    res.dstate_dparam = dz.head(prob.dim());
  }
  Vec f(m.dim());
  m.rhs(0.0, res.x0(), f);
  const double scale = 1.0 + res.x0().lpNorm<Eigen::Infinity>();
  if (f.lpNorm<Eigen::Infinity>() < o.min_speed * scale)
    return finish(fmt::format("collapsed onto an equilibrium: |f(x0)| = {:.3g}",
                              f.lpNorm<Eigen::Infinity>()));
  res.converged = true;
  return finish("converged");
}

ShootingResult shoot(const Model& m, ConstVecRef x0, double period, const ShootingOptions& o) {
  o.validate();
  if (!(std::isfinite(period) && period > 0))
    throw InputError(fmt::format("period guess {} must be > 0", period));
  m.check_state(x0, "orbit guess");
  Mat states(m.dim(), o.segments);
  states.col(0) = x0;
  if (o.segments > 1) {
    VariationalFlow flow(m, VariationalFlowOptions(o.integrator));
    for (int k = 1; k < o.segments; ++k) {
      flow.reset(0.0, states.col(k - 1), Mat());
      flow.advance(period / o.segments);
      states.col(k) = flow.state();
    }
  }
  Vec f(m.dim());
  m.rhs(0.0, x0, f);
  if (f.norm() == 0)
    throw NumericalError("orbit guess is an equilibrium (f(x0) = 0): no phase condition");
  return shoot(m, states, period, x0, f, o);
}

}  // namespace stsp
