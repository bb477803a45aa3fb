#include "stsp/continuation/equilibrium_branch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "arclength.hpp"
#include "stsp/core/error.hpp"

namespace stsp {

void ContinuationOptions::validate() const {
  auto bad = [](const char* what, double v) {
    throw InputError(fmt::format("continuation option {} = {} is invalid", what, v));
  };
  if (parameter.empty()) throw InputError("continuation needs a parameter name");
  if (!std::isfinite(target)) bad("target", target);
  if (!(ds >= 0) || !std::isfinite(ds)) bad("ds", ds);
  if (!(ds_min >= 0) || !std::isfinite(ds_min)) bad("ds_min", ds_min);
  if (!(ds_max >= 0) || !std::isfinite(ds_max)) bad("ds_max", ds_max);
  if (max_points < 2) bad("max_points", max_points);
  if (!(newton_tol > 0)) bad("newton_tol", newton_tol);
  if (newton_max_iterations < 1) bad("newton_max_iterations", newton_max_iterations);
  if (!(max_turn > 0 && max_turn < 3.2)) bad("max_turn", max_turn);
  if (!(locate_tol > 0 && locate_tol < 1)) bad("locate_tol", locate_tol);
  if (std::isinf(p_min) || std::isinf(p_max) || p_min >= p_max) bad("p_min/p_max", p_min);
}

void ContinuationOptions::check_range(const Model& m) const {
  const double p0 = m.parameter(parameter);
  const double span = std::abs(target - p0);
  if (span == 0)
    throw InputError(
        fmt::format("continuation target {} equals the start value of {}", target, parameter));
  // The default window is the range widened by its length on both sides.
  if (!std::isfinite(std::max(std::abs(p0), std::abs(target)) + 2 * span))
    throw InputError(fmt::format("continuation target {} = {} is too far from the start {}: the "
                                 "window around the range is not finite",
                                 parameter, target, p0));
  const auto at_target = m.clone();
  at_target->set_parameter(parameter, target);  // an invalid value throws, naming it
}

namespace {

// The parameter range from start to target spans this much arclength.
constexpr double kRangeArclength = 10.0;
// Largest accepted corrector displacement, relative to the step.
constexpr double kMaxCorrection = 0.3;

// Eigenvalues counted as "in the right half plane" by the detectors: a
// threshold far below any tolerance of interest, but above the rounding
// noise of a structurally zero eigenvalue.
int right_half_count(const Spectrum& s) {
  double radius = 0;
  for (Eigen::Index i = 0; i < s.eigenvalues.size(); ++i)
    radius = std::max(radius, std::abs(s.eigenvalues[i]));
  const double thr = 1e-12 * std::max(1.0, radius);
  int c = 0;
  for (Eigen::Index i = 0; i < s.eigenvalues.size(); ++i)
    if (s.eigenvalues[i].real() > thr) ++c;
  return c;
}

// The extended system F(y) = f(x; p), y = (x, p / scale), on a private copy
// of the model so the caller's model is never modified. The parameter is
// scaled so that its whole range is comparable to the states' size: with
// z0 in the hundreds and x of order 1, an unscaled arclength is almost pure
// parameter and the corrector can land on a neighbouring branch unnoticed.
class Extended {
 public:
  Extended(const Model& m, std::string param, double scale)
      : m_(m.clone()), param_(std::move(param)), n_(m.dim()), scale_(scale), f_(n_), J_(n_, n_),
        fp_(n_) {
    (void)m_->parameter(param_);  // rejects unknown names up front
  }
  int n() const { return n_; }
  Vec join(ConstVecRef x, double p) const {
    Vec y(n_ + 1);
    y.head(n_) = x;
    y[n_] = p / scale_;
    return y;
  }
  Vec join(const EquilibriumPoint& pt) const { return join(pt.x, pt.p); }
  double param(const Vec& y) const { return y[n_] * scale_; }

  // False when the parameter value is outside the model's valid range.
  bool set(double p) {
    try {
      m_->set_parameter(param_, p);
      return true;
    } catch (const InputError&) {
      return false;
    }
  }
  const Model& model() const { return *m_; }

  // F and the n x (n+1) matrix [F_x F_p]; false if p is invalid or F is not finite.
  bool eval(const Vec& y, Vec& F, Mat* A) {
    if (!set(param(y))) return false;
    const auto x = y.head(n_);
    m_->rhs(0.0, x, f_);
    F = f_;
    if (A) {
      m_->jacobian(0.0, x, J_);
      m_->parameter_derivative(param_, 0.0, x, fp_);
      A->resize(n_, n_ + 1);
      A->leftCols(n_) = J_;
      A->col(n_) = scale_ * fp_;
    }
    return F.allFinite() && (!A || A->allFinite());
  }

  detail::ArcEval evaluator() {
    return [this](const Vec& y, Vec& F, Mat* A) { return eval(y, F, A); };
  }
  std::optional<Vec> tangent(const Vec& y, const Vec& ref) {
    return detail::arclength_tangent(evaluator(), y, ref);
  }
  std::optional<detail::Corrected> correct(const Vec& base, const Vec& t, double s, double tol,
                                           int max_it) {
    return detail::arclength_correct(evaluator(), base, t, s, tol, max_it);
  }

  EquilibriumPoint point(const Vec& y, double residual, const Vec& tangent, int iterations) {
    EquilibriumPoint pt;
    pt.p = param(y);
    set(pt.p);
    NewtonResult corrected;
    corrected.converged = true;
    corrected.x = y.head(n_);
    corrected.residual = residual;
    corrected.iterations = iterations;
    static_cast<Equilibrium&>(pt) = equilibrium_from(*m_, corrected);
    pt.tangent_p = tangent[n_];
    return pt;
  }

 private:
  std::unique_ptr<Model> m_;
  std::string param_;
  int n_;
  double scale_;
  Vec f_;
  Mat J_;
  Vec fp_;
};

// A state of the branch between two accepted points, parametrised by the
// arclength s from the left one along its tangent.
struct Segment {
  Extended& ext;
  Vec base, t;
  double tol;
  int max_it;
  struct Probe {
    EquilibriumPoint pt;
    int rhp = 0;  // right-half-plane count
  };
  std::optional<Probe> at(double s) {
    auto c = ext.correct(base, t, s, tol, max_it);
    if (!c) return std::nullopt;
    auto tau = ext.tangent(c->y, t);
    if (!tau) return std::nullopt;
    Probe pr{ext.point(c->y, c->residual, *tau, c->iterations), 0};
    pr.rhp = right_half_count(pr.pt.spectrum);
    return pr;
  }
};

// The eigenvalue closest to the imaginary axis.
std::complex<double> critical_eigenvalue(const Spectrum& s) {
  std::complex<double> best = s.eigenvalues[0];
  for (Eigen::Index i = 1; i < s.eigenvalues.size(); ++i)
    if (std::abs(s.eigenvalues[i].real()) < std::abs(best.real())) best = s.eigenvalues[i];
  return best;
}

using detail::bisect;

// Special points between accepted branch points a and b (b = a's corrector at s_b).
void detect(Extended& ext, const ContinuationOptions& o, const EquilibriumPoint& a,
            const Vec& ta, const EquilibriumPoint& b, double s_b, int index,
            std::vector<SpecialPoint>& out) {
  Segment seg{ext, ext.join(a), ta, o.newton_tol, o.newton_max_iterations + 5};
  const double tol = o.locate_tol * std::max(1.0, s_b);
  std::vector<SpecialPoint> found;
  auto emit = [&](const std::string& type, double s, int multiplicity) {
    auto pr = seg.at(s);
    if (!pr) return;
    SpecialPoint sp;
    sp.type = type;
    sp.point = pr->pt;
    sp.point.type = type;
    sp.after_index = index;
    const auto crit = critical_eigenvalue(pr->pt.spectrum);
    sp.critical_re = crit.real();
    sp.omega = type == "H" ? std::abs(crit.imag()) : 0.0;
    sp.multiplicity = multiplicity;
    found.push_back(std::move(sp));
  };

  // Fold: the parameter component of the tangent changes sign.
  std::optional<double> s_fold;
  if ((a.tangent_p > 0) != (b.tangent_p > 0)) {
    const bool left = a.tangent_p > 0;
    auto [lo, hi] = bisect(0.0, s_b, tol, [&](double s) {
      auto pr = seg.at(s);
      return pr ? ((pr->pt.tangent_p > 0) == left) : true;
    });
    s_fold = 0.5 * (lo + hi);
    emit("LP", *s_fold, 1);
  }

  // Eigenvalue crossings: walk the interval, locating each change of the
  // right-half-plane count in turn.
  const int rhp_b = right_half_count(b.spectrum);
  double lo = 0.0;
  int rhp_lo = right_half_count(a.spectrum);
  for (int guard = 0; guard < 2 * ext.n() + 2 && rhp_lo != rhp_b; ++guard) {
    const int cur = rhp_lo;
    auto [l, h] = bisect(lo, s_b, tol, [&](double s) {
      auto pr = seg.at(s);
      return pr ? pr->rhp == cur : true;
    });
    auto right = seg.at(h);
    if (!right) break;
    const double s_star = 0.5 * (l + h);
    auto mid = seg.at(s_star);
    if (!mid) break;
    const auto crit = critical_eigenvalue(mid->pt.spectrum);
    const int change = std::abs(right->rhp - cur);
    const double radius = mid->pt.spectrum.eigenvalues.cwiseAbs().maxCoeff();
    const bool complex = std::abs(crit.imag()) > 1e-7 * std::max(1.0, radius);
    if (complex) {
      emit("H", s_star, std::max(1, change / 2));
    } else if (!s_fold) {  // a real eigenvalue through 0 next to a fold is the fold's
      emit("BP", s_star, change);
    }
    lo = h;
    rhp_lo = right->rhp;
  }
  std::sort(found.begin(), found.end(), [&](const SpecialPoint& x, const SpecialPoint& y) {
    return ta.dot(ext.join(x.point) - ext.join(a)) < ta.dot(ext.join(y.point) - ext.join(a));
  });
  for (auto& sp : found) out.push_back(std::move(sp));
}

}  // namespace

EquilibriumBranch continue_equilibrium(const Model& m, ConstVecRef x0,
                                       const ContinuationOptions& opts) {
  opts.validate();
  m.check_state(x0, "continuation start");
  EquilibriumBranch br;
  br.parameter = opts.parameter;
  const double p0 = m.parameter(opts.parameter);
  opts.check_range(m);
  const double span = std::abs(opts.target - p0);
  Extended ext(m, opts.parameter, span / kRangeArclength);
  const int n = m.dim();
  const double ds_max = opts.ds_max > 0 ? opts.ds_max : kRangeArclength / 20.0;
  const double ds_min = opts.ds_min > 0 ? opts.ds_min : ds_max * 1e-8;
  double ds = std::min(opts.ds > 0 ? opts.ds : kRangeArclength / 200.0, ds_max);
  const double dir = opts.target > p0 ? 1.0 : -1.0;
  const double q_target = ext.join(x0, opts.target)[n];
  const double p_min = std::isnan(opts.p_min) ? std::min(p0, opts.target) - span : opts.p_min;
  const double p_max = std::isnan(opts.p_max) ? std::max(p0, opts.target) + span : opts.p_max;

  NewtonOptions no;
  no.ftol = opts.newton_tol;
  const NewtonResult start = newton_equilibrium(ext.model(), x0, no);
  if (!start.converged) {
    br.status = "no equilibrium at the start: " + start.reason;
    br.failed = true;
    return br;
  }
  Vec y = ext.join(start.x, p0);
  Vec e_p = Vec::Zero(n + 1);
  e_p[n] = dir;
  auto t0 = ext.tangent(y, e_p);
  if (!t0) {
    br.status = "no tangent at the start (singular extended Jacobian)";
    br.failed = true;
    return br;
  }
  Vec t = *t0;
  if (t[n] * dir < 0) t = -t;
  br.points.push_back(ext.point(y, start.residual, t, start.iterations));
  br.points.back().type = "EP";

  const double cos_turn = std::cos(opts.max_turn);
  while (static_cast<int>(br.points.size()) < opts.max_points) {
    if (ds < ds_min) {
      br.status = fmt::format("step size fell below {:.3g} at {} = {:.10g}", ds_min, opts.parameter,
                              ext.param(y));
      br.failed = true;
      return br;
    }
    if (ext.param(y) < p_min || ext.param(y) > p_max) {
      br.status = fmt::format("the branch left the window [{:.10g}, {:.10g}] at {} = {:.10g}", p_min,
                              p_max, opts.parameter, ext.param(y));
      return br;
    }
    const EquilibriumPoint prev = br.points.back();
    const std::size_t first_special = br.special.size();
    const int prev_index = static_cast<int>(br.points.size()) - 1;
    // The last step lands exactly on the target with the parameter fixed, so
    // a target on the edge of the valid range (z0 = 0, U_max = 1) is reachable.
    if (t[n] * dir > 0 && (y[n] + ds * t[n] - q_target) * dir >= 0) {
      const double s_end = (q_target - y[n]) / t[n];
      ext.set(opts.target);
      const Vec guess = y.head(n) + s_end * t.head(n);
      const NewtonResult end = newton_equilibrium(ext.model(), guess, no);
      std::optional<Vec> te;
      Vec y_end;
      if (end.converged) {
        y_end = ext.join(end.x, opts.target);
        y_end[n] = q_target;
        if ((y_end - (y + s_end * t)).norm() <= kMaxCorrection * s_end) te = ext.tangent(y_end, t);
      }
      if (!te || te->dot(t) < cos_turn) {
        ds = 0.5 * std::min(ds, s_end);
        continue;
      }
      EquilibriumPoint last = ext.point(y_end, end.residual, *te, end.iterations);
      last.p = opts.target;
      last.type = "EP";
      detect(ext, opts, prev, t, last, t.dot(y_end - y), prev_index, br.special);
      for (std::size_t k = first_special; k < br.special.size(); ++k)
        br.points.push_back(br.special[k].point);
      br.points.push_back(last);
      br.completed = true;
      br.status = "reached target";
      return br;
    }
    auto c = ext.correct(y, t, ds, opts.newton_tol, opts.newton_max_iterations);
    std::optional<Vec> tn;
    // A corrector that moved far from its predictor has jumped to another
    // branch (the predictor error of a smooth branch is O(ds^2)).
    if (c && (c->y - (y + ds * t)).norm() <= kMaxCorrection * ds) tn = ext.tangent(c->y, t);
    if (!tn || tn->dot(t) < cos_turn) {
      ds *= 0.5;
      continue;
    }
    EquilibriumPoint next = ext.point(c->y, c->residual, *tn, c->iterations);
    detect(ext, opts, prev, t, next, ds, prev_index, br.special);
    for (std::size_t k = first_special; k < br.special.size(); ++k)
      br.points.push_back(br.special[k].point);
    br.points.push_back(next);
    y = c->y;
    t = *tn;
    // Few corrector iterations: the predictor was good, lengthen the step.
    if (c->iterations <= 3) ds = std::min(ds * 1.5, ds_max);
    else if (c->iterations >= 6) ds *= 0.7;
  }
  br.status = fmt::format("stopped after {} points at {} = {:.10g}", opts.max_points,
                          opts.parameter, ext.param(y));
  return br;
}

}  // namespace stsp
