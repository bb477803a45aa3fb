#include "stsp/continuation/cycle_branch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <optional>

#include "arclength.hpp"
#include "stsp/core/error.hpp"

namespace stsp {

void CycleContinuationOptions::validate() const {
  base.validate();
  if (segments < 1) throw InputError(fmt::format("segments = {} must be >= 1", segments));
  integrator.validate();
  if (integrator.method == Method::Rosenbrock4)
    throw InputError("cycle continuation needs bdf, adams or dopri5 (shooting sensitivities)");
  if (!(tolerance > 0)) throw InputError(fmt::format("tolerance = {} must be > 0", tolerance));
  if (max_iterations < 1)
    throw InputError(fmt::format("max iterations = {} must be >= 1", max_iterations));
  if (!(unit_band > 0)) throw InputError(fmt::format("unit band = {} must be > 0", unit_band));
  if (!(min_amplitude >= 0))
    throw InputError(fmt::format("min amplitude = {} must be >= 0", min_amplitude));
}

namespace {

constexpr double kRangeArclength = 10.0;  // as for equilibria
constexpr double kMaxCorrection = 0.3;

// The shooting residual with the parameter as an extra unknown, on a private
// model copy: Y = (x_0 .. x_{m-1}, T, p / scale).
class CycleSystem {
 public:
  CycleSystem(const Model& m, const CycleContinuationOptions& o, double scale)
      : m_(m.clone()), o_(o), scale_(scale),
        shoot_(*m_, o.segments, o.integrator, o.base.parameter) {}
  int N() const { return shoot_.size(); }
  int n() const { return shoot_.dim(); }
  double param(const Vec& Y) const { return Y[N()] * scale_; }
  const Model& model() const { return *m_; }
  ShootingProblem& problem() { return shoot_; }

  bool set(double p) {
    try {
      m_->set_parameter(o_.base.parameter, p);
      return true;
    } catch (const InputError&) {
      return false;
    }
  }

  void anchor_at(ConstVecRef x0) {
    Vec f(n());
    m_->rhs(0.0, x0, f);
    shoot_.set_phase_anchor(x0, f);
  }

  bool eval(const Vec& Y, Vec& F, Mat* A) {
    if (!set(param(Y)) || !(Y[N() - 1] > 0)) return false;
    F.resize(N());
    try {
      if (A) {
        Mat J;
        Vec dp;
        shoot_.evaluate(Y.head(N()), F, &J, &dp);
        A->resize(N(), N() + 1);
        A->leftCols(N()) = J;
        A->col(N()) = scale_ * dp;
      } else {
        shoot_.evaluate(Y.head(N()), F);
      }
    } catch (const NumericalError&) {
      return false;
    }
    // Relative to the state's size, as the shooting convergence test.
    const double s = 1.0 + Y.head(n()).lpNorm<Eigen::Infinity>();
    F /= s;
    if (A) *A /= s;
    return F.allFinite() && (!A || A->allFinite());
  }
  detail::ArcEval evaluator() {
    return [this](const Vec& y, Vec& F, Mat* A) { return eval(y, F, A); };
  }

  // Floquet data and amplitude at a converged Y.
  std::optional<CyclePoint> point(const Vec& Y, double residual, const Vec& tangent, int its) {
    CyclePoint pt;
    pt.p = param(Y);
    if (!set(pt.p)) return std::nullopt;
    pt.period = Y[N() - 1];
    pt.x0 = Y.head(n());
    pt.residual = residual;
    pt.tangent_p = tangent[N()];
    pt.iterations = its;
    try {
      Vec r(N());
      std::vector<Mat> segs;
      shoot_.evaluate(Y.head(N()), r, nullptr, nullptr, &segs);
      pt.floquet = floquet_analysis(*m_, pt.x0, pt.period, monodromy_from_segments(segs));
      const Trajectory tr = integrate_grid(*m_, pt.x0, 0.0, pt.period, pt.period / 200,
                                           o_.integrator);
      const int units = m_->units() > 0 ? m_->units() : m_->dim();
      for (int i = 0; i < units; ++i)
        pt.amplitude = std::max(pt.amplitude, 0.5 * (tr.x.row(i).maxCoeff() - tr.x.row(i).minCoeff()));
    } catch (const NumericalError&) {
      return std::nullopt;
    }
    const auto& fl = pt.floquet;
    const double band = std::max(o_.unit_band, 10.0 * fl.trivial_distance);
    for (Eigen::Index k = 0; k < fl.multipliers.size(); ++k)
      if (k != fl.trivial && std::abs(fl.multipliers[k]) > 1.0 + band) ++pt.outside;
    return pt;
  }

 private:
  std::unique_ptr<Model> m_;
  const CycleContinuationOptions& o_;
  double scale_;
  ShootingProblem shoot_;
};

// The nontrivial multiplier closest to the unit circle.
std::complex<double> critical_multiplier(const FloquetResult& fl) {
  std::complex<double> best(NAN, NAN);
  double dist = INFINITY;
  for (Eigen::Index k = 0; k < fl.multipliers.size(); ++k) {
    if (k == fl.trivial) continue;
    const double d = std::abs(std::abs(fl.multipliers[k]) - 1.0);
    if (d < dist) {
      dist = d;
      best = fl.multipliers[k];
    }
  }
  return best;
}

void detect(CycleSystem& sys, const CycleContinuationOptions& o, const CyclePoint& a,
            const Vec& Ya, const Vec& ta, const CyclePoint& b, double s_b, double tol_r,
            std::vector<CycleSpecialPoint>& out) {
  const double tol = o.base.locate_tol * std::max(1.0, s_b) * 1e3;  // each probe is a shooting
  auto probe = [&](double s) -> std::optional<CyclePoint> {
    auto c = detail::arclength_correct(sys.evaluator(), Ya, ta, s, tol_r, o.max_iterations + 4);
    if (!c) return std::nullopt;
    auto tau = detail::arclength_tangent(sys.evaluator(), c->y, ta);
    if (!tau) return std::nullopt;
    return sys.point(c->y, c->residual, *tau, c->iterations);
  };
  std::vector<CycleSpecialPoint> found;
  auto emit = [&](const std::string& type, double s) {
    auto pt = probe(s);
    if (!pt) return;
    pt->type = type;
    found.push_back({type, *pt, critical_multiplier(pt->floquet)});
  };
  std::optional<double> s_fold;
  if ((a.tangent_p > 0) != (b.tangent_p > 0)) {
    const bool left = a.tangent_p > 0;
    auto [lo, hi] = detail::bisect(0.0, s_b, tol, [&](double s) {
      auto pt = probe(s);
      return pt ? ((pt->tangent_p > 0) == left) : true;
    });
    s_fold = 0.5 * (lo + hi);
    emit("LPC", *s_fold);
  }
  double lo = 0.0;
  int cur = a.outside;
  for (int guard = 0; guard < sys.n() + 2 && cur != b.outside; ++guard) {
    auto [l, h] = detail::bisect(lo, s_b, tol, [&](double s) {
      auto pt = probe(s);
      return pt ? pt->outside == cur : true;
    });
    auto right = probe(h);
    auto mid = probe(0.5 * (l + h));
    if (!right || !mid) break;
    const auto mu = critical_multiplier(mid->floquet);
    const double arg = std::abs(std::arg(mu));
    std::string type = arg > std::numbers::pi - 1e-3 ? "PD" : arg < 1e-3 ? "BPC" : "NS";
    // A real multiplier through +1 in the interval of a fold is the fold's.
    if (type == "BPC" && s_fold) type.clear();
    if (!type.empty()) emit(type, 0.5 * (l + h));
    lo = h;
    cur = right->outside;
  }
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) {
    return x.point.p < y.point.p;
  });
  if (b.p < a.p) std::reverse(found.begin(), found.end());
  for (auto& f : found) out.push_back(std::move(f));
}

}  // namespace

CycleBranch continue_cycle(const Model& m, ConstVecRef x0, double period,
                           const CycleContinuationOptions& o) {
  o.validate();
  m.check_state(x0, "cycle continuation start");
  CycleBranch br;
  br.parameter = o.base.parameter;
  const double p0 = m.parameter(o.base.parameter);
  o.base.check_range(m);
  const double span = std::abs(o.base.target - p0);
  ShootingOptions so;
  so.segments = o.segments;
  so.integrator = o.integrator;
  const ShootingResult start = shoot(m, x0, period, so);
  if (!start.converged) {
    br.status = "no periodic orbit at the start: " + start.message;
    br.failed = true;
    return br;
  }
  CycleSystem sys(m, o, span / kRangeArclength);
  const int N = sys.N();
  const double ds_max = o.base.ds_max > 0 ? o.base.ds_max : kRangeArclength / 20.0;
  const double ds_min = o.base.ds_min > 0 ? o.base.ds_min : ds_max * 1e-6;
  double ds = std::min(o.base.ds > 0 ? o.base.ds : kRangeArclength / 200.0, ds_max);
  const double dir = o.base.target > p0 ? 1.0 : -1.0;
  const double q_target = o.base.target / (span / kRangeArclength);
  const double p_min = std::isnan(o.base.p_min) ? std::min(p0, o.base.target) - span : o.base.p_min;
  const double p_max = std::isnan(o.base.p_max) ? std::max(p0, o.base.target) + span : o.base.p_max;
  const double tol_r = o.tolerance;

  Vec Y(N + 1);
  Y.head(N) = sys.problem().pack(start.states, start.period);
  Y[N] = p0 / (span / kRangeArclength);
  sys.anchor_at(Y.head(sys.n()));
  Vec e_p = Vec::Zero(N + 1);
  e_p[N] = dir;
  auto t0 = detail::arclength_tangent(sys.evaluator(), Y, e_p);
  std::optional<CyclePoint> first;
  if (t0) first = sys.point(Y, start.residual_norm, *t0, start.iterations);
  if (!first) {
    br.status = "no tangent or Floquet analysis at the start";
    br.failed = true;
    return br;
  }
  Vec t = *t0;
  br.points.push_back(*first);
  br.points.back().type = "EP";
  const double cos_turn = std::cos(o.base.max_turn);

  while (static_cast<int>(br.points.size()) < o.base.max_points) {
    if (ds < ds_min) {
      br.status = fmt::format("step size fell below {:.3g} at {} = {:.10g}", ds_min,
                              o.base.parameter, sys.param(Y));
      br.failed = true;
      return br;
    }
    const double p_now = sys.param(Y);
    if (p_now < p_min || p_now > p_max) {
      br.status = fmt::format("the branch left the window [{:.10g}, {:.10g}] at {} = {:.10g}", p_min,
                              p_max, o.base.parameter, p_now);
      return br;
    }
    // The last step is shortened to end on the target.
    const bool last_step = t[N] * dir > 0 && (Y[N] + ds * t[N] - q_target) * dir >= 0;
    const double step = last_step ? (q_target - Y[N]) / t[N] : ds;
    // The last step fixes the parameter on the target instead of the arclength.
    Vec e_q = Vec::Zero(N + 1);
    e_q[N] = 1.0;
    auto c = last_step ? detail::arclength_correct(sys.evaluator(), Y + step * t, e_q, 0.0, tol_r,
                                                   o.max_iterations)
                       : detail::arclength_correct(sys.evaluator(), Y, t, step, tol_r,
                                                   o.max_iterations);
    std::optional<Vec> tn;
    if (c && (c->y - (Y + step * t)).norm() <= kMaxCorrection * step)
      tn = detail::arclength_tangent(sys.evaluator(), c->y, t);
    std::optional<CyclePoint> next;
    if (tn && tn->dot(t) >= cos_turn) next = sys.point(c->y, c->residual, *tn, c->iterations);
    if (!next) {
      ds = 0.5 * step;
      continue;
    }
    if (next->amplitude < o.min_amplitude * (1.0 + next->x0.lpNorm<Eigen::Infinity>())) {
      br.status = fmt::format("the cycle shrank onto an equilibrium (a Hopf point) near {} = {:.10g}",
                              o.base.parameter, next->p);
      return br;
    }
    const std::size_t first_special = br.special.size();
    detect(sys, o, br.points.back(), Y, t, *next, t.dot(c->y - Y), tol_r, br.special);
    // A "fold" where the amplitude passes through zero is the branch running
    // through its Hopf point onto the half-period-shifted copy of itself.
    for (std::size_t k = first_special; k < br.special.size(); ++k) {
      const auto& sp = br.special[k].point;
      if (sp.amplitude < o.min_amplitude * (1.0 + sp.x0.lpNorm<Eigen::Infinity>())) {
        br.special.resize(k);
        for (std::size_t j = first_special; j < k; ++j) br.points.push_back(br.special[j].point);
        br.status = fmt::format(
            "the cycle shrank onto an equilibrium (a Hopf point) near {} = {:.10g}",
            o.base.parameter, sp.p);
        return br;
      }
    }
    for (std::size_t k = first_special; k < br.special.size(); ++k)
      br.points.push_back(br.special[k].point);
    Y = c->y;
    t = *tn;
    sys.anchor_at(Y.head(sys.n()));
    if (last_step) {
      next->type = "EP";
      br.points.push_back(*next);
      br.completed = true;
      br.status = "reached target";
      return br;
    }
    br.points.push_back(*next);
    if (c->iterations <= 3) ds = std::min(ds * 1.5, ds_max);
    else if (c->iterations >= 6) ds *= 0.7;
  }
  br.status = fmt::format("stopped after {} points at {} = {:.10g}", o.base.max_points,
                          o.base.parameter, sys.param(Y));
  return br;
}

Vec hopf_cycle_guess(const Model& m, const SpecialPoint& hopf, double radius) {
  auto mm = m.clone();
  Mat J(m.dim(), m.dim());
  mm->jacobian(0.0, hopf.point.x, J);
  Eigen::EigenSolver<Mat> es(J, true);
  Eigen::Index best = 0;
  for (Eigen::Index k = 1; k < es.eigenvalues().size(); ++k)
    if (std::abs(es.eigenvalues()[k].real()) + std::abs(std::abs(es.eigenvalues()[k].imag()) - hopf.omega) <
        std::abs(es.eigenvalues()[best].real()) + std::abs(std::abs(es.eigenvalues()[best].imag()) - hopf.omega))
      best = k;
  Vec v = es.eigenvectors().col(best).real();
  if (v.lpNorm<Eigen::Infinity>() == 0) v = es.eigenvectors().col(best).imag();
  return hopf.point.x + radius * v / v.lpNorm<Eigen::Infinity>();
}

}  // namespace stsp
