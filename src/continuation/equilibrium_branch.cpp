#include "stsp/continuation/equilibrium_branch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <optional>

#include "arclength.hpp"
#include "roots.hpp"
#include "stsp/core/error.hpp"

namespace stsp {

void ContinuationOptions::validate() const {
  auto bad = [](const char* what, double v) {
    throw InputError(fmt::format("continuation option {} = {} is invalid", what, v));
  };
  if (parameter.empty()) throw InputError("continuation needs a parameter name");
  if (!std::isfinite(target)) bad("target", target);
  detail::check_arclength_steps("continuation option", {ds, ds_min, ds_max, max_points, newton_tol,
                                       newton_max_iterations, max_turn, locate_tol});
  if (std::isinf(p_min) || std::isinf(p_max) || p_min >= p_max) bad("p_min/p_max", p_min);
  for (double v : at)
    if (!std::isfinite(v)) bad("at", v);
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
  double scale() const { return scale_; }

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
    Vec y, tangent;
  };
  std::optional<Probe> finish(const detail::Corrected& c) {
    auto tau = ext.tangent(c.y, t);
    if (!tau) return std::nullopt;
    return Probe{ext.point(c.y, c.residual, *tau, c.iterations), c.y, *tau};
  }
  std::optional<Probe> at(double s) {
    auto c = ext.correct(base, t, s, tol, max_it);
    if (!c) return std::nullopt;
    return finish(*c);
  }
  // The point with the (scaled) parameter fixed at q, from the predictor at s.
  std::optional<Probe> fixed(double q, double s_guess) {
    Vec guess = base + s_guess * t;
    guess[ext.n()] = q;
    Vec e_q = Vec::Zero(ext.n() + 1);
    e_q[ext.n()] = 1.0;
    auto c = detail::arclength_correct(ext.evaluator(), guess, e_q, 0.0, tol, max_it);
    if (!c) return std::nullopt;
    c->y[ext.n()] = q;
    return finish(*c);
  }
  // Only the parameter of the corrected point (the fold search).
  std::optional<double> parameter(double s) {
    auto c = ext.correct(base, t, s, tol, max_it);
    if (!c) return std::nullopt;
    return ext.param(c->y);
  }
};

// The eigenvalue closest to the imaginary axis.
std::complex<double> critical_eigenvalue(const Spectrum& s) {
  std::complex<double> best = s.eigenvalues[0];
  for (Eigen::Index i = 1; i < s.eigenvalues.size(); ++i)
    if (std::abs(s.eigenvalues[i].real()) < std::abs(best.real())) best = s.eigenvalues[i];
  return best;
}

double spectral_radius(const Spectrum& s) {
  return std::max(1.0, s.eigenvalues.cwiseAbs().maxCoeff());
}

// Sign of det J: (-1)^(number of negative real eigenvalues).
int det_sign(const Spectrum& s) {
  const double tiny = 1e-12 * spectral_radius(s);
  int neg = 0;
  for (Eigen::Index i = 0; i < s.eigenvalues.size(); ++i)
    if (std::abs(s.eigenvalues[i].imag()) <= tiny && s.eigenvalues[i].real() < 0) ++neg;
  return neg % 2 ? -1 : 1;
}

// The mean real part of the eigenvalues of ranks [r, r + m) (sorted by
// decreasing real part): a cluster's mean is well-conditioned even where
// its members, split by rounding, are not.
double ranked_re(const Spectrum& s, int r, int m) {
  double sum = 0;
  for (int k = r; k < r + m; ++k) sum += s.eigenvalues[k].real();
  return sum / m;
}

// Special points between accepted branch points a and b (b = a's corrector at s_b).
void detect(Extended& ext, const ContinuationOptions& o, const EquilibriumPoint& a,
            const Vec& ta, const EquilibriumPoint& b, double s_b, int index,
            std::vector<SpecialPoint>& out, std::vector<std::string>& notes) {
  Segment seg{ext, ext.join(a), ta, o.newton_tol, o.newton_max_iterations + 5};
  const double xtol = o.locate_tol * std::max(1.0, s_b);
  std::vector<std::pair<double, SpecialPoint>> found;
  auto emit = [&](const std::string& type, double s, const Segment::Probe& pr, int multiplicity,
                  std::complex<double> crit) {
    SpecialPoint sp;
    sp.type = type;
    sp.point = pr.pt;
    sp.point.type = type;
    sp.after_index = index;
    sp.critical_re = crit.real();
    sp.omega = type == "H" ? std::abs(crit.imag()) : 0.0;
    sp.multiplicity = multiplicity;
    sp.tolerance = 1e-8 * spectral_radius(pr.pt.spectrum);
    sp.tangent = pr.tangent;
    sp.tangent[ext.n()] *= ext.scale();
    sp.tangent.normalize();
    if (type != "UZ" && !(std::abs(sp.critical_re) <= sp.tolerance)) {
      notes.push_back(fmt::format("{} candidate near {} = {:.10g} not reported: critical Re = {:.2e} "
                                  "exceeds {:.1e}",
                                  type, o.parameter, pr.pt.p, sp.critical_re, sp.tolerance));
      return;
    }
    found.emplace_back(s, std::move(sp));
  };

  // Fold: the parameter's turning point, by Brent's search for the extremum
  // of p along the arclength.
  std::optional<double> s_fold;
  std::optional<Segment::Probe> fold;
  if ((a.tangent_p > 0) != (b.tangent_p > 0)) {
    const double sign = a.tangent_p > 0 ? -1.0 : 1.0;
    auto f = [&](double s) -> std::optional<double> {
      auto p = seg.parameter(s);
      if (!p) return std::nullopt;
      return sign * *p;
    };
    s_fold = detail::brent_minimize(f, 0.0, s_b, 1e-9 * s_b);
    if (s_fold) fold = seg.at(*s_fold);
    if (fold) {
      // Its critical eigenvalue: the real one closest to zero.
      std::complex<double> crit(INFINITY, 0);
      for (Eigen::Index k = 0; k < fold->pt.spectrum.eigenvalues.size(); ++k) {
        const auto l = fold->pt.spectrum.eigenvalues[k];
        if (std::abs(l.imag()) <= 1e-9 * spectral_radius(fold->pt.spectrum) &&
            std::abs(l.real()) < std::abs(crit.real()))
          crit = l;
      }
      emit("LP", *s_fold, *fold, 1, crit);
    }
  }

  // Eigenvalues through the imaginary axis. The count in the right half
  // plane and the sign of det J change together as expected for one real
  // eigenvalue (count by 1, sign flips) or one pair (count by 2, no flip);
  // any other combination (a pair and a real eigenvalue crossing in
  // opposite directions within one step) splits the interval until each
  // part holds a plain crossing.
  struct End {
    double s;
    EquilibriumPoint pt;
  };
  std::function<void(const End&, const End&, int)> scan = [&](const End& lo, const End& hi, int depth) {
    const int ra = right_half_count(lo.pt.spectrum), rb = right_half_count(hi.pt.spectrum);
    const bool flip = det_sign(lo.pt.spectrum) != det_sign(hi.pt.spectrum);
    if (ra == rb && !flip) return;
    const int delta = std::abs(rb - ra);
    if ((delta % 2 == 1) != flip || delta == 0) {
      if (depth >= 20 || hi.s - lo.s <= xtol) {
        notes.push_back(fmt::format("eigenvalue crossings near {} = {:.10g} could not be separated",
                                    o.parameter, hi.pt.p));
        return;
      }
      const double mid = 0.5 * (lo.s + hi.s);
      auto pm = seg.at(mid);
      if (!pm) return;
      const End m{mid, pm->pt};
      scan(lo, m, depth + 1);
      scan(m, hi, depth + 1);
      return;
    }
    const std::size_t found_before = found.size();
    for (int r = std::min(ra, rb); r < std::max(ra, rb);) {
      int width = 1;
      auto g = [&](double s) -> std::optional<double> {
        auto pr = seg.at(s);
        if (!pr) return std::nullopt;
        return ranked_re(pr->pt.spectrum, r, width);
      };
      auto root = detail::illinois(g, lo.s, ranked_re(lo.pt.spectrum, r, 1), hi.s,
                                   ranked_re(hi.pt.spectrum, r, 1), xtol, 0.0);
      std::optional<Segment::Probe> pr;
      if (root) pr = seg.at(*root);
      if (!pr) {
        // The secant's probes left the corrector's reach (a long step, or
        // another eigenvalue reordering nearby): what this interval found is
        // dropped and its halves are searched instead.
        if (depth < 20 && hi.s - lo.s > xtol) {
          found.resize(found_before);
          const double mid = 0.5 * (lo.s + hi.s);
          if (auto pm = seg.at(mid)) {
            const End m{mid, pm->pt};
            scan(lo, m, depth + 1);
            scan(m, hi, depth + 1);
            return;
          }
        }
        // At a branch point the extended Jacobian is singular, so within
        // about 1e-6 of it corrected points cannot be had; the two bracketing
        // points are then close enough that the branch between them is a
        // straight line to rounding, and the crossing is interpolated on it.
        auto plo = seg.at(lo.s), phi = seg.at(hi.s);
        const double glo = ranked_re(lo.pt.spectrum, r, 1), ghi = ranked_re(hi.pt.spectrum, r, 1);
        if (plo && phi && (glo > 0) != (ghi > 0)) {
          const double w = glo / (glo - ghi);
          const Vec y = plo->y + w * (phi->y - plo->y);
          Vec tau = plo->tangent + w * (phi->tangent - plo->tangent);
          tau.normalize();
          Vec F;
          if (ext.eval(y, F, nullptr)) {
            pr = Segment::Probe{ext.point(y, F.lpNorm<Eigen::Infinity>(), tau, 0), y, tau};
            root = lo.s + w * (hi.s - lo.s);
          }
        }
      }
      if (!pr) {
        notes.push_back(fmt::format("an eigenvalue crossing between {} = {:.10g} and {:.10g} could "
                                    "not be located",
                                    o.parameter, lo.pt.p, hi.pt.p));
        ++r;
        continue;
      }
      // The eigenvalues that cross here together (a double eigenvalue of a
      // symmetric state, both members of a pair): located again on their mean.
      const auto& ev = pr->pt.spectrum.eigenvalues;
      const double ctol = 1e-5 * spectral_radius(pr->pt.spectrum);
      while (r + width < ev.size() && std::abs(ev[r + width] - ev[r]) <= ctol) ++width;
      // A conjugate partner is next in the order (same real part).
      if (std::abs(ev[r].imag()) > ctol) {
        width = 0;
        for (Eigen::Index k = r; k < ev.size() && std::abs(ev[k].real() - ev[r].real()) <= ctol; ++k)
          ++width;
      }
      if (width > 1) {
        const double ga = ranked_re(lo.pt.spectrum, r, width), gb = ranked_re(hi.pt.spectrum, r, width);
        auto root2 = detail::illinois(g, lo.s, ga, hi.s, gb, xtol, 0.0);
        if (root2) {
          if (auto pr2 = seg.at(*root2)) {
            root = root2;
            pr = pr2;
          }
        }
      }
      const auto& ev2 = pr->pt.spectrum.eigenvalues;
      std::complex<double> crit = ev2[r];
      crit.real(ranked_re(pr->pt.spectrum, r, width));
      const bool complex = std::abs(ev2[r].imag()) > ctol;
      if (complex) {
        crit.imag(std::abs(ev2[r].imag()));
        emit("H", *root, *pr, std::max(1, width / 2), crit);
      } else if (!(fold && std::abs(pr->pt.p - fold->pt.p) <= 1e-8 * (1.0 + std::abs(fold->pt.p)))) {
        // (A real eigenvalue through 0 at the fold is the fold's.)
        emit("BP", *root, *pr, width, crit);
      }
      r += width;
    }
  };
  scan(End{0.0, a}, End{s_b, b}, 0);

  // Requested parameter values.
  for (double v : o.at) {
    if (!((a.p - v) * (b.p - v) < 0 || b.p == v)) continue;
    const double s_lin = s_b * (v - a.p) / (b.p - a.p);
    auto pr = seg.fixed(v / ext.scale(), s_lin);
    if (!pr) {
      notes.push_back(fmt::format("no point at {} = {:.10g}", o.parameter, v));
      continue;
    }
    pr->pt.p = v;
    emit("UZ", s_lin, *pr, 1, critical_eigenvalue(pr->pt.spectrum));
  }
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& [s, sp] : found) out.push_back(std::move(sp));
}

// The continuation loop from the accepted point y with unit tangent t.
void run(Extended& ext, const ContinuationOptions& opts, double p0, Vec y, Vec t,
         EquilibriumBranch& br) {
  const int n = ext.n();
  const double span = std::abs(opts.target - p0);
  const double ds_max = opts.ds_max > 0 ? opts.ds_max : kRangeArclength / 20.0;
  const double ds_min = opts.ds_min > 0 ? opts.ds_min : ds_max * 1e-8;
  double ds = std::min(opts.ds > 0 ? opts.ds : kRangeArclength / 200.0, ds_max);
  const double dir = opts.target > p0 ? 1.0 : -1.0;
  const double q_target = opts.target / ext.scale();
  const double p_min = std::isnan(opts.p_min) ? std::min(p0, opts.target) - span : opts.p_min;
  const double p_max = std::isnan(opts.p_max) ? std::max(p0, opts.target) + span : opts.p_max;
  NewtonOptions no;
  no.ftol = opts.newton_tol;
  const double cos_turn = std::cos(opts.max_turn);
  detail::ProgressShare share(p0, opts.target, opts.progress);
  while (static_cast<int>(br.points.size()) < opts.max_points) {
    share.at(ext.param(y));
    if (ds < ds_min) {
      br.status = fmt::format("step size fell below {:.3g} at {} = {:.10g}", ds_min, opts.parameter,
                              ext.param(y));
      br.failed = true;
      return;
    }
    if (ext.param(y) < p_min || ext.param(y) > p_max) {
      br.status = fmt::format("the branch left the window [{:.10g}, {:.10g}] at {} = {:.10g}", p_min,
                              p_max, opts.parameter, ext.param(y));
      return;
    }
    const EquilibriumPoint prev = br.points.back();
    const int prev_index = static_cast<int>(br.points.size()) - 1;
    std::vector<SpecialPoint> found;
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
      detect(ext, opts, prev, t, last, t.dot(y_end - y), prev_index, found, br.notes);
      for (auto& sp : found) {
        br.points.push_back(sp.point);
        br.special.push_back(std::move(sp));
      }
      br.points.push_back(last);
      br.completed = true;
      br.status = "reached target";
      return;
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
    detect(ext, opts, prev, t, next, ds, prev_index, found, br.notes);
    for (auto& sp : found) {
      br.points.push_back(sp.point);
      br.special.push_back(std::move(sp));
    }
    br.points.push_back(next);
    y = c->y;
    t = *tn;
    // Few corrector iterations: the predictor was good, lengthen the step.
    if (c->iterations <= 3) ds = std::min(ds * 1.5, ds_max);
    else if (c->iterations >= 6) ds *= 0.7;
  }
  br.status = fmt::format("stopped after {} points at {} = {:.10g}", opts.max_points,
                          opts.parameter, ext.param(y));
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
  const double dir = opts.target > p0 ? 1.0 : -1.0;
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
  run(ext, opts, p0, y, t, br);
  return br;
}

EquilibriumBranch continue_equilibrium_from_bp(const Model& m, const SpecialPoint& bp,
                                               const ContinuationOptions& opts, int direction) {
  opts.validate();
  if (bp.type != "BP") throw InputError(fmt::format("branch switching needs a BP point, not {}", bp.type));
  if (direction != 1 && direction != -1)
    throw InputError(fmt::format("branch direction {} must be +1 or -1", direction));
  const int n = m.dim();
  if (bp.tangent.size() != n + 1) throw InputError("the branch point carries no tangent");
  EquilibriumBranch br;
  br.parameter = opts.parameter;
  const double p0 = bp.point.p;
  const double span = std::abs(opts.target - p0);
  if (span == 0) throw InputError(fmt::format("continuation target {} equals the branch point's {}",
                                              opts.target, opts.parameter));
  Extended ext(m, opts.parameter, span / kRangeArclength);
  Vec y = ext.join(bp.point.x, p0);
  // The branch's own tangent in the scaled coordinates.
  Vec tb = bp.tangent;
  tb[n] /= ext.scale();
  tb.normalize();
  // The null space of [f_x f_p] is two-dimensional at a branch point: the
  // crossing branch's direction is the part orthogonal to this one.
  Vec F;
  Mat A;
  if (!ext.eval(y, F, &A)) {
    br.failed = true;
    br.status = "the branch point is not a valid state";
    return br;
  }
  Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullV);
  const Mat V = svd.matrixV();
  Vec phi = V.col(n);
  Vec other = V.col(n - 1);
  // Of the two smallest right singular vectors, the combination orthogonal to tb.
  Mat B(n + 1, 2);
  B << phi, other;
  const Vec c = B.transpose() * tb;
  phi = B * Vec((Vec(2) << -c[1], c[0]).finished());
  if (!(phi.norm() > 0)) {
    br.failed = true;
    br.status = "no second direction at the branch point";
    return br;
  }
  phi.normalize();
  phi *= direction;
  br.points.push_back(bp.point);
  br.points.back().type = "EP";
  // The first step along phi, then the ordinary loop.
  const double ds = std::min(opts.ds > 0 ? opts.ds : kRangeArclength / 200.0,
                             opts.ds_max > 0 ? opts.ds_max : kRangeArclength / 20.0);
  for (double step = ds; step > ds * 1e-4; step *= 0.5) {
    auto cc = ext.correct(y, phi, step, opts.newton_tol, opts.newton_max_iterations);
    if (!cc) continue;
    auto tn = ext.tangent(cc->y, phi);
    if (!tn) continue;
    br.points.push_back(ext.point(cc->y, cc->residual, *tn, cc->iterations));
    run(ext, opts, p0, cc->y, *tn, br);
    return br;
  }
  br.failed = true;
  br.status = "the crossing branch could not be started next to the branch point";
  return br;
}

std::optional<SpecialPoint> locate_hopf(const Model& m, const std::string& parameter,
                                        ConstVecRef x_guess, double p_guess, double omega_guess,
                                        double p_step) {
  auto mm = m.clone();
  const int n = m.dim();
  Vec x = x_guess;
  Mat J(n, n);
  NewtonOptions no;
  no.ftol = 1e-12;
  std::complex<double> lam(0.0, omega_guess);
  struct Eval {
    double re = 0;
    Vec x;
    Spectrum spectrum;
    std::complex<double> lam;
    double residual = 0;
  };
  auto eval = [&](double p) -> std::optional<Eval> {
    try {
      mm->set_parameter(parameter, p);
    } catch (const InputError&) {
      return std::nullopt;
    }
    const NewtonResult nr = newton_equilibrium(*mm, x, no);
    if (!nr.converged) return std::nullopt;
    x = nr.x;
    mm->jacobian(0.0, x, J);
    Eval e;
    e.x = x;
    e.residual = nr.residual;
    e.spectrum = analyse_spectrum(J);
    double best = INFINITY;
    for (Eigen::Index k = 0; k < e.spectrum.eigenvalues.size(); ++k) {
      const auto l = e.spectrum.eigenvalues[k];
      if (l.imag() <= 0) continue;
      const double d = std::abs(l - lam);
      if (d < best) {
        best = d;
        e.lam = l;
      }
    }
    if (!std::isfinite(best)) return std::nullopt;
    lam = e.lam;  // follow the pair
    e.re = e.lam.real();
    return e;
  };
  double p0 = p_guess, p1 = p_guess + p_step;
  auto e0 = eval(p0);
  if (!e0) return std::nullopt;
  auto e1 = eval(p1);
  if (!e1) return std::nullopt;
  for (int it = 0; it < 40; ++it) {
    if (e1->re == e0->re) break;
    const double p2 = p1 - e1->re * (p1 - p0) / (e1->re - e0->re);
    auto e2 = eval(p2);
    if (!e2) return std::nullopt;
    p0 = p1;
    e0 = e1;
    p1 = p2;
    e1 = e2;
    if (std::abs(p1 - p0) <= 1e-14 * (1.0 + std::abs(p1)) || e1->re == 0) break;
  }
  const double radius = e1->spectrum.eigenvalues.cwiseAbs().maxCoeff();
  if (!(std::abs(e1->re) <= 1e-9 * std::max(1.0, radius))) return std::nullopt;
  SpecialPoint sp;
  sp.type = "H";
  sp.point.p = p1;
  sp.point.x = e1->x;
  sp.point.residual = e1->residual;
  sp.point.spectrum = e1->spectrum;
  sp.point.type = "H";
  sp.critical_re = e1->re;
  sp.omega = e1->lam.imag();
  sp.multiplicity = 0;
  for (Eigen::Index k = 0; k < e1->spectrum.eigenvalues.size(); ++k) {
    const auto l = e1->spectrum.eigenvalues[k];
    if (l.imag() > 0 && std::abs(l - e1->lam) <= 1e-6 * std::max(1.0, std::abs(e1->lam)))
      ++sp.multiplicity;
  }
  return sp;
}

}  // namespace stsp
