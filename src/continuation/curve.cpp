#include "stsp/continuation/curve.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <memory>

#include "arclength.hpp"
#include "curve_derivatives.hpp"
#include "curve_system.hpp"
#include "roots.hpp"
#include "stsp/core/error.hpp"

namespace stsp {

void CurveOptions::validate() const {
  auto bad = [](const char* what, double v) {
    throw InputError(fmt::format("curve option {} = {} is invalid", what, v));
  };
  if (type != "H" && type != "LP" && type != "LPC" && type != "PD" && type != "NS")
    throw InputError(fmt::format("curve type '{}' is not one of: H, LP, LPC, PD, NS", type));
  if (parameter.empty() || vary.empty()) throw InputError("a curve needs two parameter names");
  if (parameter == vary)
    throw InputError(fmt::format("a curve needs two different parameters, not {} twice", vary));
  if (!std::isfinite(target)) bad("target", target);
  detail::check_arclength_steps("curve option", {ds, ds_min, ds_max, max_points, newton_tol,
                                       newton_max_iterations, max_turn, locate_tol});
  for (double v : at)
    if (!std::isfinite(v)) bad("at", v);
}

namespace {

constexpr double kRangeArclength = 10.0;
constexpr double kMaxCorrection = 0.3;

double radius_of(const Spectrum& s) {
  return std::max(1.0, s.eigenvalues.cwiseAbs().maxCoeff());
}

using detail::CurveSystem;

detail::ArcEval evaluator(CurveSystem& sys) {
  return [&sys](const Vec& y, Vec& F, Mat* A) { return sys.eval(y, F, A); };
}

// What the test functions need at one point.
struct Probe {
  CurvePoint pt;
  Vec y, tangent;
  // The spectrum without the critical eigenvalue(s), in decreasing real part.
  std::vector<std::complex<double>> rest;
  double scalar = NAN;  // cusp or GH test function (sign-continuous along the curve)
  Vec w;                // LP: the left null vector, oriented by continuity
};

int right_count(const std::vector<std::complex<double>>& ev, double radius) {
  int c = 0;
  for (const auto& l : ev)
    if (l.real() > 1e-12 * radius) ++c;
  return c;
}
int det_sign(const std::vector<std::complex<double>>& ev, double radius) {
  int neg = 0;
  for (const auto& l : ev)
    if (std::abs(l.imag()) <= 1e-12 * radius && l.real() < 0) ++neg;
  return neg % 2 ? -1 : 1;
}

class Evaluator {
 public:
  explicit Evaluator(CurveSystem& sys) : sys_(sys) {}

  // The point record and test functions at a corrected y; w_ref orients the
  // LP's left null vector.
  std::optional<Probe> probe(const Vec& y, double residual, const Vec& tangent, const Vec& w_ref) {
    const int n = sys_.n();
    Probe pr;
    pr.y = y;
    pr.tangent = tangent;
    auto& pt = pr.pt;
    pt.p = sys_.p1(y);
    pt.q = sys_.p2(y);
    pt.x = y.head(n);
    pt.residual = residual;
    if (!sys_.set(y)) return std::nullopt;
    const Model& m = sys_.model();
    const detail::Multilinear ml(m, pt.x);
    try {
      pt.spectrum = analyse_spectrum(ml.jacobian());
    } catch (const NumericalError&) {
      return std::nullopt;
    }
    const auto& ev = pt.spectrum.eigenvalues;
    const double radius = radius_of(pt.spectrum);
    std::vector<bool> critical(static_cast<std::size_t>(ev.size()), false);
    if (sys_.hopf()) {
      // The two eigenvalues with λ^2 closest to -κ: the pair ±iω of a Hopf
      // point, ±μ of a neutral saddle, the double zero at Bogdanov-Takens.
      const double kappa = sys_.kappa(y);
      pt.kappa = kappa;
      pt.neutral_saddle = kappa <= 0;
      pt.omega = kappa > 0 ? std::sqrt(kappa) : 0.0;
      auto miss = [&](Eigen::Index k) { return std::abs(ev[k] * ev[k] + kappa); };
      Eigen::Index best = -1, second = -1;
      for (Eigen::Index k = 0; k < ev.size(); ++k) {
        if (best < 0 || miss(k) < miss(best)) {
          second = best;
          best = k;
        } else if (second < 0 || miss(k) < miss(second)) {
          second = k;
        }
      }
      if (second < 0) return std::nullopt;
      // Half their sum: the pair's real part, or how far ±μ are from
      // opposite; zero on the curve either way.
      pt.critical_re = 0.5 * (ev[best] + ev[second]).real();
      critical[static_cast<std::size_t>(best)] = true;
      critical[static_cast<std::size_t>(second)] = true;
      if (kappa > 0) {
        if (auto l1 = first_lyapunov_coefficient(m, pt.x, pt.omega)) {
          pt.coefficient = *l1;
          pr.scalar = *l1;
        }
      }
    } else {
      Eigen::Index best = -1;
      // Near a Bogdanov-Takens point the Jordan block's two eigenvalues
      // split like the square root of rounding, often into a complex pair:
      // within that split they count as real.
      auto real = [&](Eigen::Index k) {
        return std::abs(ev[k].imag()) <= 1e-9 * radius || std::abs(ev[k]) <= 1e-6 * radius;
      };
      for (Eigen::Index k = 0; k < ev.size(); ++k)
        if (real(k) && (best < 0 || std::abs(ev[k].real()) < std::abs(ev[best].real())))
          best = k;
      if (best < 0) return std::nullopt;
      pt.critical_re = ev[best].real();
      critical[static_cast<std::size_t>(best)] = true;
      // The cusp test: <w, B(v, v)> with unit v along the curve's null
      // vector and w the unit left null vector, turned to agree with the
      // previous point's so the sign is continuous across a Jordan block.
      Vec v = y.segment(n, n);
      v.normalize();
      Eigen::JacobiSVD<Mat> svd(ml.jacobian(), Eigen::ComputeFullU);
      Vec w = svd.matrixU().col(n - 1);
      if (w_ref.size() == n ? w.dot(w_ref) < 0 : w.dot(v) < 0) w = -w;
      pr.w = w;
      const double wBvv = w.dot(ml.B(v, v));
      pr.scalar = wBvv;
      const double wv = w.dot(v);
      if (std::abs(wv) > 1e-12) pt.coefficient = wBvv / (2 * wv);
    }
    for (Eigen::Index k = 0; k < ev.size(); ++k)
      if (!critical[static_cast<std::size_t>(k)]) pr.rest.push_back(ev[k]);
    return pr;
  }

 private:
  CurveSystem& sys_;
};

struct Segment {
  CurveSystem& sys;
  Evaluator& ev;
  Vec base, t, w_ref;
  double tol;
  int max_it;
  std::optional<Probe> at(double s) {
    auto c = detail::arclength_correct(evaluator(sys), base, t, s, tol, max_it);
    if (!c) return std::nullopt;
    auto tau = detail::arclength_tangent(evaluator(sys), c->y, t);
    if (!tau) return std::nullopt;
    return ev.probe(c->y, c->residual, *tau, w_ref);
  }
  // The point with the second parameter fixed at q (scaled), from the predictor at s.
  std::optional<Probe> fixed(double q, double s_guess) {
    Vec guess = base + s_guess * t;
    guess[sys.i2()] = q;
    Vec e = Vec::Zero(sys.size());
    e[sys.i2()] = 1.0;
    auto c = detail::arclength_correct(evaluator(sys), guess, e, 0.0, tol, max_it);
    if (!c) return std::nullopt;
    auto tau = detail::arclength_tangent(evaluator(sys), c->y, t);
    if (!tau) return std::nullopt;
    return ev.probe(c->y, c->residual, *tau, w_ref);
  }
};

// The smallest |λ| of the real eigenvalues other than the critical one.
double second_zero(const Probe& pr) {
  const double radius = radius_of(pr.pt.spectrum);
  double best = INFINITY;
  for (const auto& l : pr.rest)
    if (std::abs(l.imag()) <= 1e-9 * radius) best = std::min(best, std::abs(l.real()));
  return best;
}

// The root of a test function along the segment where the extended system
// is singular near the root itself (a real eigenvalue that breaks the
// state's symmetry makes a branch point of the curve, where correctors do
// not converge): bisection on its sign over the probes that do converge,
// then the point interpolated linearly between the two closest, where the
// curve is a straight line to rounding. The point's checks are its own.
template <class Value>
std::optional<std::pair<double, Probe>> bisect_singular(Segment& seg, CurveSystem& sys,
                                                        Evaluator& evl, Value value,
                                                        const Probe& a, const Probe& b,
                                                        double s_b, double xtol,
                                                        double max_residual) {
  double lo = 0, hi = s_b;
  Probe plo = a, phi = b;
  double glo = value(a), ghi = value(b);
  if (!std::isfinite(glo) || !std::isfinite(ghi) || (glo > 0) == (ghi > 0)) return std::nullopt;
  for (int it = 0; it < 200 && hi - lo > xtol; ++it) {
    std::optional<Probe> pm;
    double sm = 0;
    for (double f : {0.5, 0.25, 0.75}) {
      sm = lo + f * (hi - lo);
      pm = seg.at(sm);
      if (pm && std::isfinite(value(*pm))) break;
      pm.reset();
    }
    if (!pm) break;
    const double gm = value(*pm);
    if ((gm > 0) == (glo > 0)) {
      lo = sm;
      glo = gm;
      plo = std::move(*pm);
    } else {
      hi = sm;
      ghi = gm;
      phi = std::move(*pm);
    }
  }
  const double w = glo / (glo - ghi);
  const Vec y = plo.y + w * (phi.y - plo.y);
  Vec tau = plo.tangent + w * (phi.tangent - plo.tangent);
  tau.normalize();
  Vec F;
  if (!sys.eval(y, F, nullptr)) return std::nullopt;
  // Only where the bracket shrank onto the curve: the interpolated point
  // solves the extended system nearly as well as a corrected one.
  if (!(F.lpNorm<Eigen::Infinity>() <= max_residual)) return std::nullopt;
  auto pr = evl.probe(y, F.lpNorm<Eigen::Infinity>(), tau, plo.w);
  if (!pr) return std::nullopt;
  return std::make_pair(lo + w * (hi - lo), std::move(*pr));
}

// Codimension-two points between the accepted probes a and b.
void detect(CurveSystem& sys, Evaluator& ev, const CurveOptions& o, const Probe& a, const Probe& b,
            double s_b, int index, std::vector<std::pair<double, Codim2Point>>& found,
            std::vector<std::string>& notes) {
  Segment seg{sys, ev, a.y, a.tangent, a.w, o.newton_tol, o.newton_max_iterations + 5};
  const double xtol = o.locate_tol * std::max(1.0, s_b);
  const bool hopf = sys.hopf();
  auto emit = [&](const std::string& type, double s, const Probe& pr, const std::string& what,
                  double check, double tol) {
    Codim2Point cp;
    cp.type = type;
    cp.point = pr.pt;
    cp.point.type = type;
    cp.after_index = index;
    cp.check_name = what;
    cp.check = check;
    cp.tolerance = tol;
    if (type != "UZ" && !(std::abs(check) <= tol)) {
      notes.push_back(fmt::format("{} candidate near ({}, {}) = ({:.10g}, {:.10g}) not reported: "
                                  "|{}| = {:.2e} exceeds {:.1e}",
                                  type, o.parameter, o.vary, pr.pt.p, pr.pt.q, what,
                                  std::abs(check), tol));
      return;
    }
    found.emplace_back(s, std::move(cp));
  };

  if (hopf && (a.pt.kappa > 0) != (b.pt.kappa > 0)) {
    // Bogdanov-Takens: κ = ω^2 passes zero and the Hopf points go over into
    // neutral saddles; κ is an unknown of a system regular there, so the
    // secant on it converges like anywhere else.
    auto g = [&](double s) -> std::optional<double> {
      auto pr = seg.at(s);
      if (!pr) return std::nullopt;
      return pr->pt.kappa;
    };
    auto root = detail::illinois(g, 0.0, a.pt.kappa, s_b, b.pt.kappa, xtol, 0.0);
    std::optional<Probe> pr;
    if (root) pr = seg.at(*root);
    if (!pr) {
      notes.push_back(fmt::format("a BT near ({}, {}) = ({:.10g}, {:.10g}) could not be located",
                                  o.parameter, o.vary, b.pt.p, b.pt.q));
    } else {
      const double radius = radius_of(pr->pt.spectrum);
      emit("BT", *root, *pr, "kappa", pr->pt.kappa, 1e-10 * radius * radius);
    }
  }
  // The tests of the Hopf points (ZH, HH, GH) only where both ends are Hopf
  // points; the neutral saddles' real pair would make false ones.
  if (!hopf || (a.pt.kappa > 0 && b.pt.kappa > 0)) {
    // Eigenvalues other than the critical ones through the imaginary axis.
    const double ra_radius = radius_of(a.pt.spectrum), rb_radius = radius_of(b.pt.spectrum);
    const int ra = right_count(a.rest, ra_radius), rb = right_count(b.rest, rb_radius);
    const bool flip = det_sign(a.rest, ra_radius) != det_sign(b.rest, rb_radius);
    if (ra != rb || flip) {
      const int delta = std::abs(ra - rb);
      const bool real = delta == 1 && flip;
      const bool pair = delta == 2 && !flip;
      if (!real && !pair) {
        notes.push_back(fmt::format("eigenvalue crossings near ({}, {}) = ({:.10g}, {:.10g}) could "
                                    "not be separated",
                                    o.parameter, o.vary, b.pt.p, b.pt.q));
      } else {
        const auto r = static_cast<std::size_t>(std::min(ra, rb));
        auto g = [&](double s) -> std::optional<double> {
          auto pr = seg.at(s);
          if (!pr || pr->rest.size() <= r) return std::nullopt;
          return pr->rest[r].real();
        };
        auto root = detail::illinois(g, 0.0, a.rest[r].real(), s_b, b.rest[r].real(), xtol, 0.0);
        std::optional<Probe> pr;
        if (root) pr = seg.at(*root);
        if (!pr || pr->rest.size() <= r) {
          auto value = [r](const Probe& q) { return q.rest.size() > r ? q.rest[r].real() : NAN; };
          if (auto sing = bisect_singular(seg, sys, ev, value, a, b, s_b, xtol, 1e3 * o.newton_tol)) {
            root = sing->first;
            pr = std::move(sing->second);
          }
        }
        if (!pr || pr->rest.size() <= r) {
          notes.push_back(fmt::format("an eigenvalue crossing near ({}, {}) = ({:.10g}, {:.10g}) "
                                      "could not be located",
                                      o.parameter, o.vary, b.pt.p, b.pt.q));
        } else {
          const double radius = radius_of(pr->pt.spectrum);
          const double re = pr->rest[r].real();
          if (real && !hopf) {
            // Two zero eigenvalues are a Bogdanov-Takens point only as a
            // Jordan block (J of rank n - 1). Where a symmetry-breaking
            // eigenvalue reaches zero on a fold of a symmetric state the
            // kernel is two-dimensional instead: a fold meeting a branch
            // point, with no Hopf curve through it.
            const int n = sys.n();
            Mat J(n, n);
            sys.set(pr->y);
            sys.model().jacobian(0.0, pr->pt.x, J);
            const Vec sv = Eigen::JacobiSVD<Mat>(J).singularValues();
            if (n >= 2 && sv[n - 2] <= 1e-6 * radius) {
              notes.push_back(fmt::format(
                  "BT candidate near ({}, {}) = ({:.10g}, {:.10g}) not reported: the double zero "
                  "eigenvalue has a two-dimensional kernel (second smallest singular value of J "
                  "{:.2e} <= {:.1e}), a fold meeting a branch point",
                  o.parameter, o.vary, pr->pt.p, pr->pt.q, sv[n - 2], 1e-6 * radius));
            } else {
              // The eigenvalues of a Jordan block split like the square
              // root of rounding, hence the wider tolerance.
              emit("BT", *root, *pr, "lambda_2",
                   std::max(std::abs(re), std::abs(pr->pt.critical_re)), 1e-6 * radius);
            }
          } else if (real) {
            emit("ZH", *root, *pr, "Re lambda_0", re, 1e-8 * radius);
          } else {
            emit(hopf ? "HH" : "ZH", *root, *pr, hopf ? "Re of the second pair" : "Re of the pair",
                 re, 1e-8 * radius);
          }
        }
      }
    }

    // Sign changes of the normal-form test function.
    if (std::isfinite(a.scalar) && std::isfinite(b.scalar) && (a.scalar > 0) != (b.scalar > 0)) {
      auto g = [&](double s) -> std::optional<double> {
        auto pr = seg.at(s);
        if (!pr || !std::isfinite(pr->scalar)) return std::nullopt;
        return pr->scalar;
      };
      auto root = detail::illinois(g, 0.0, a.scalar, s_b, b.scalar, xtol, 0.0);
      std::optional<Probe> pr;
      if (root) pr = seg.at(*root);
      if (!pr || !std::isfinite(pr->scalar)) {
        auto value = [](const Probe& q) { return q.scalar; };
        if (auto sing = bisect_singular(seg, sys, ev, value, a, b, s_b, xtol, 1e3 * o.newton_tol)) {
          root = sing->first;
          pr = std::move(sing->second);
        }
      }
      const char* type = hopf ? "GH" : "CP";
      if (!pr || !std::isfinite(pr->scalar)) {
        notes.push_back(fmt::format("a {} near ({}, {}) = ({:.10g}, {:.10g}) could not be located",
                                    type, o.parameter, o.vary, b.pt.p, b.pt.q));
      } else if (double second = second_zero(*pr); !hopf && second <= 1e-5 * radius_of(pr->pt.spectrum)) {
        // Where the fold meets a branch point (a symmetric state's double
        // eigenvalue) the kernel is two-dimensional and the test function's
        // null vectors are any mix of the two: its sign change there is not a
        // cusp.
        notes.push_back(fmt::format("CP candidate near ({}, {}) = ({:.10g}, {:.10g}) not reported: a "
                                    "second real eigenvalue is at zero too ({:.2e})",
                                    o.parameter, o.vary, pr->pt.p, pr->pt.q, second));
      } else {
        // The differences behind the test function carry a relative error
        // near 1e-8 of its terms, which cancel where it vanishes.
        emit(type, *root, *pr, hopf ? "l1" : "<w, B(v,v)>", pr->scalar,
             1e-5 * std::max(std::abs(a.scalar), std::abs(b.scalar)));
      }
    }

  }

  for (double v : o.at) {
    if (!((a.pt.q - v) * (b.pt.q - v) < 0 || b.pt.q == v)) continue;
    const double s_lin = s_b * (v - a.pt.q) / (b.pt.q - a.pt.q);
    auto pr = seg.fixed(v / sys.scale(), s_lin);
    if (!pr) {
      notes.push_back(fmt::format("no point at {} = {:.10g}", o.vary, v));
      continue;
    }
    pr->pt.q = v;
    emit("UZ", s_lin, *pr, "", 0, 0);
  }
}

}  // namespace

BifurcationCurve continue_curve(const Model& m, const SpecialPoint& start, const CurveOptions& o) {
  o.validate();
  (void)m.parameter(o.parameter);
  const double q0 = m.parameter(o.vary);  // unknown names throw, naming them
  if (start.type != o.type)
    throw InputError(fmt::format("a curve of {} points needs an {} point to start from, not {}",
                                 o.type, o.type, start.type));
  if (o.type == "H" && start.multiplicity > 1)
    throw InputError(fmt::format(
        "the Hopf point at {} = {:.10g} has {} pairs on the imaginary axis at once (an "
        "equivariant Hopf point of a symmetric state): its critical eigenspace is {}-dimensional "
        "and no curve of simple Hopf points passes through it",
        o.parameter, start.point.p, start.multiplicity, 2 * start.multiplicity));
  const double span = std::abs(o.target - q0);
  if (span == 0)
    throw InputError(fmt::format("curve target {} equals the start value of {}", o.target, o.vary));
  {
    auto probe = m.clone();
    probe->set_parameter(o.vary, o.target);  // an invalid target throws, naming it
  }
  BifurcationCurve cv;
  cv.type = o.type;
  cv.parameter = o.parameter;
  cv.vary = o.vary;
  // κ̂ = κ / ω0 is ω0 at the start, the old unknown's size there.
  const double kappa_scale = o.type == "H" && start.omega > 0 ? start.omega : 1.0;
  CurveSystem sys(m, o.parameter, o.vary, o.type == "H", span / kRangeArclength, kappa_scale);
  Evaluator evl(sys);
  const int n = m.dim();
  const int N = sys.size();
  if (!sys.set(start.point.p, q0)) {
    cv.failed = true;
    cv.status = "the start point's parameters are not valid";
    return cv;
  }
  // The start: the special point with its null vector(s).
  Vec y = Vec::Zero(N);
  y.head(n) = start.point.x;
  y[sys.i1()] = start.point.p / sys.scale();
  y[sys.i2()] = q0 / sys.scale();
  Mat J(n, n);
  sys.model().jacobian(0.0, start.point.x, J);
  if (o.type == "LP") {
    Eigen::JacobiSVD<Mat> svd(J, Eigen::ComputeFullV);
    const Vec v = svd.matrixV().col(n - 1);
    y.segment(n, n) = v;
    sys.set_normalisation(v);
  } else {
    using CMat = Eigen::MatrixXcd;
    const CMat M = J.cast<std::complex<double>>() -
                   std::complex<double>(0, start.omega) * CMat::Identity(n, n);
    Eigen::JacobiSVD<CMat> svd(M, Eigen::ComputeFullV);
    const Eigen::VectorXcd q = svd.matrixV().col(n - 1);
    // The vector of the pair's real plane: Re q at the phase where it is
    // longest (Re q ⟂ Im q), far from any degenerate normalisation.
    const Vec a = q.real(), b = q.imag();
    const double th = 0.5 * std::atan2(-2 * a.dot(b), a.squaredNorm() - b.squaredNorm());
    y.segment(n, n) = std::cos(th) * a - std::sin(th) * b;
    y[sys.ikappa()] = start.omega * start.omega / kappa_scale;
    Vec dummy = Vec::Ones(N);
    sys.renormalise(y, dummy);
  }
  // Newton at the fixed second parameter tightens the start.
  Vec e2 = Vec::Zero(N);
  e2[sys.i2()] = 1.0;
  auto c0 = detail::arclength_correct(evaluator(sys), y, e2, 0.0, o.newton_tol,
                                      o.newton_max_iterations + 5);
  if (!c0) {
    cv.failed = true;
    cv.status = "the extended system does not converge at the start point";
    return cv;
  }
  y = c0->y;
  const double dir = o.target > q0 ? 1.0 : -1.0;
  auto t0 = detail::arclength_tangent(evaluator(sys), y, dir * e2);
  if (!t0) {
    cv.failed = true;
    cv.status = "no tangent at the start point (the extended system is singular there)";
    return cv;
  }
  Vec t = *t0;
  if (t[sys.i2()] * dir < 0) t = -t;
  auto first = evl.probe(y, c0->residual, t, Vec());
  if (!first) {
    cv.failed = true;
    cv.status = "no spectrum at the start point";
    return cv;
  }
  Probe prev = *first;
  prev.pt.type = "EP";
  cv.points.push_back(prev.pt);
  const Vec y_start = y;

  const double ds_max = o.ds_max > 0 ? o.ds_max : kRangeArclength / 20.0;
  const double ds_min = o.ds_min > 0 ? o.ds_min : ds_max * 1e-8;
  double ds = std::min(o.ds > 0 ? o.ds : kRangeArclength / 200.0, ds_max);
  const double q_target = o.target / sys.scale();
  const double q_lo = std::min(q0, o.target) - span, q_hi = std::max(q0, o.target) + span;
  const double cos_turn = std::cos(o.max_turn);
  double travelled = 0;
  auto state_distance = [&](const Vec& a, const Vec& b) {
    Vec d(n + 2);
    d.head(n) = a.head(n) - b.head(n);
    d[n] = a[sys.i1()] - b[sys.i1()];
    d[n + 1] = a[sys.i2()] - b[sys.i2()];
    return d.norm();
  };
  auto accept = [&](Probe next, double s, bool last) {
    std::vector<std::pair<double, Codim2Point>> found;
    detect(sys, evl, o, prev, next, s, static_cast<int>(cv.points.size()) - 1, found, cv.notes);
    std::sort(found.begin(), found.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [s_found, cp] : found) {
      cv.points.push_back(cp.point);
      cv.special.push_back(std::move(cp));
    }
    if (last) next.pt.type = "EP";
    cv.points.push_back(next.pt);
    sys.renormalise(next.y, next.tangent);
    // The tangent of the renormalised system.
    if (auto tn = detail::arclength_tangent(evaluator(sys), next.y, next.tangent))
      next.tangent = *tn;
    prev = std::move(next);
  };
  while (static_cast<int>(cv.points.size()) < o.max_points) {
    if (ds < ds_min) {
      cv.failed = true;
      cv.status = fmt::format("step size fell below {:.3g} at ({}, {}) = ({:.10g}, {:.10g})",
                              ds_min, o.parameter, o.vary, prev.pt.p, prev.pt.q);
      return cv;
    }
    const double qy = prev.y[sys.i2()] * sys.scale();
    if (qy < q_lo || qy > q_hi) {
      cv.status = fmt::format("the curve left the window [{:.10g}, {:.10g}] of {} at {} = {:.10g}",
                              q_lo, q_hi, o.vary, o.parameter, prev.pt.p);
      return cv;
    }
    const Vec& yp = prev.y;
    const Vec& tp = prev.tangent;
    // The last step lands exactly on the target.
    if (tp[sys.i2()] * dir > 0 && (yp[sys.i2()] + ds * tp[sys.i2()] - q_target) * dir >= 0) {
      const double s_end = (q_target - yp[sys.i2()]) / tp[sys.i2()];
      Vec guess = yp + s_end * tp;
      guess[sys.i2()] = q_target;
      auto c = detail::arclength_correct(evaluator(sys), guess, e2, 0.0, o.newton_tol,
                                         o.newton_max_iterations);
      std::optional<Vec> te;
      if (c && (c->y - (yp + s_end * tp)).norm() <= kMaxCorrection * s_end)
        te = detail::arclength_tangent(evaluator(sys), c->y, tp);
      std::optional<Probe> pr;
      if (te && te->dot(tp) >= cos_turn) pr = evl.probe(c->y, c->residual, *te, prev.w);
      if (!pr) {
        ds = 0.5 * std::min(ds, s_end);
        continue;
      }
      pr->pt.q = o.target;
      accept(std::move(*pr), tp.dot(c->y - yp), true);
      cv.completed = true;
      cv.status = "reached target";
      return cv;
    }
    auto c = detail::arclength_correct(evaluator(sys), yp, tp, ds, o.newton_tol,
                                       o.newton_max_iterations);
    std::optional<Vec> tn;
    if (c && (c->y - (yp + ds * tp)).norm() <= kMaxCorrection * ds)
      tn = detail::arclength_tangent(evaluator(sys), c->y, tp);
    std::optional<Probe> pr;
    if (tn && tn->dot(tp) >= cos_turn) pr = evl.probe(c->y, c->residual, *tn, prev.w);
    if (!pr) {
      ds *= 0.5;
      continue;
    }
    const int its = c->iterations;
    accept(std::move(*pr), ds, false);
    travelled += ds;
    // Back at the start after a loop: a closed curve.
    if (travelled > 4 * ds_max && state_distance(prev.y, y_start) < ds) {
      cv.closed = true;
      cv.points.back().type = "EP";
      cv.status = fmt::format("the curve closed after {} points", cv.points.size());
      return cv;
    }
    if (its <= 3) ds = std::min(ds * 1.5, ds_max);
    else if (its >= 6) ds *= 0.7;
  }
  cv.status = fmt::format("stopped after {} points at ({}, {}) = ({:.10g}, {:.10g})", o.max_points,
                          o.parameter, o.vary, prev.pt.p, prev.pt.q);
  return cv;
}

}  // namespace stsp
