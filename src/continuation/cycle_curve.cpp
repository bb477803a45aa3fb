#include "stsp/continuation/cycle_curve.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>

#include "stsp/core/error.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "arclength.hpp"
#include "second_variation.hpp"

namespace stsp {

namespace {

struct Flow {
  Vec phi;
  Mat M;  // empty when the tangents were not asked for
};

Flow flow(const Model& base, const std::string& pn, const std::string& qn, ConstVecRef u,
          const IntegratorOptions& io, bool tangents) {
  const int n = base.dim();
  auto m = base.clone();
  m->set_parameter(pn, u[n + 1]);
  m->set_parameter(qn, u[n + 2]);
  VariationalFlow fl(*m, VariationalFlowOptions(io));
  fl.reset(0.0, u.head(n), tangents ? Mat(Mat::Identity(n, n)) : Mat(n, 0));
  fl.advance(u[n]);
  return {fl.state(), tangents ? fl.tangents() : Mat()};
}

Vec rhs_at(const Model& base, const std::string& pn, const std::string& qn, ConstVecRef u,
           ConstVecRef x) {
  const int n = base.dim();
  auto m = base.clone();
  m->set_parameter(pn, u[n + 1]);
  m->set_parameter(qn, u[n + 2]);
  Vec f(n);
  m->rhs(0.0, x, f);
  return f;
}

// The matrix whose singularity is the bifurcation.
Mat critical_matrix(const std::string& type, const Mat& M, const Vec& fphi, const Vec& fref) {
  const Eigen::Index n = M.rows();
  if (type == "PD") return M + Mat::Identity(n, n);
  Mat A = Mat::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = M - Mat::Identity(n, n);
  A.topRightCorner(n, 1) = fphi;
  A.bottomLeftCorner(1, n) = fref.transpose();
  return A;
}

double bordered_g(const Mat& A, ConstVecRef b, ConstVecRef c) {
  const Eigen::Index N = A.rows();
  Mat B = Mat::Zero(N + 1, N + 1);
  B.topLeftCorner(N, N) = A;
  B.topRightCorner(N, 1) = b;
  B.bottomLeftCorner(1, N) = c.transpose();
  Vec r = Vec::Zero(N + 1);
  r[N] = 1.0;
  return Eigen::PartialPivLU<Mat>(B).solve(r)[N];
}

struct Eval {
  Vec F;
  Mat M, A;
  Vec phi;
};

Eval evaluate(const Model& m, const std::string& type, const std::string& pn,
              const std::string& qn, ConstVecRef u, ConstVecRef x_ref, ConstVecRef b,
              ConstVecRef c, const IntegratorOptions& io) {
  const int n = m.dim();
  const Flow fl = flow(m, pn, qn, u, io, true);
  const Vec fref = rhs_at(m, pn, qn, u, x_ref);
  const Vec fphi = rhs_at(m, pn, qn, u, fl.phi);
  Eval e;
  e.F.resize(n + 2);
  e.F.head(n) = fl.phi - u.head(n);
  e.F[n] = fref.dot(u.head(n) - x_ref);
  e.A = critical_matrix(type, fl.M, fphi, fref);
  e.F[n + 1] = bordered_g(e.A, b, c);
  e.M = fl.M;
  e.phi = fl.phi;
  return e;
}

double fd_step(double v) { return 1e-6 * (1.0 + std::abs(v)); }

struct Checks {
  double trivial = 0, critical = 0, tolerance = 0;
};

// The check bounds: a simple multiplier is as accurate as the trivial one;
// a Jordan block splits by the square root of the monodromy's error.
constexpr double kPdFloor = 1e-7, kPdFactor = 100.0;
constexpr double kLpcFloor = 1e-4, kLpcFactor = 100.0;

Checks multiplier_checks(const std::string& type, const Mat& M) {
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Mat>(M, false).eigenvalues();
  std::vector<std::pair<double, std::complex<double>>> d1;
  double dm1 = INFINITY;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    d1.emplace_back(std::abs(mu[i] - 1.0), mu[i]);
    dm1 = std::min(dm1, std::abs(mu[i] + 1.0));
  }
  std::sort(d1.begin(), d1.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Checks ch;
  if (type == "PD") {
    ch.trivial = d1[0].first;
    ch.critical = dm1;
    ch.tolerance = std::max(kPdFloor, kPdFactor * ch.trivial);
  } else {
    // At a fold the two multipliers at 1 form a Jordan block: an error e in
    // M splits them by about sqrt(e), while their mean stays accurate to e.
    ch.trivial = std::abs(0.5 * (d1[0].second + d1[1].second) - 1.0);
    ch.critical = 0.5 * std::abs(d1[0].second - d1[1].second);
    ch.tolerance = std::max(kLpcFloor, kLpcFactor * std::sqrt(ch.trivial));
  }
  return ch;
}

void borders(const Mat& A, Vec& b, Vec& c) {
  Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  b = svd.matrixU().col(A.rows() - 1);
  c = svd.matrixV().col(A.cols() - 1);
}

}  // namespace

CycleCurveSystem cycle_curve_system(const Model& m, const std::string& type,
                                    const std::string& pn, const std::string& qn, ConstVecRef u,
                                    ConstVecRef x_ref, ConstVecRef b, ConstVecRef c,
                                    const IntegratorOptions& io, bool finite_differences) {
  const int n = m.dim();
  const Eval e = evaluate(m, type, pn, qn, u, x_ref, b, c, io);
  CycleCurveSystem s;
  s.F = e.F;
  s.J = Mat::Zero(n + 2, n + 3);
  if (finite_differences) {
    for (int i = 0; i < n + 3; ++i) {
      Vec up = u, um = u;
      const double h = fd_step(u[i]);
      up[i] += h;
      um[i] -= h;
      s.J.col(i) = (evaluate(m, type, pn, qn, up, x_ref, b, c, io).F -
                    evaluate(m, type, pn, qn, um, x_ref, b, c, io).F) / (2 * h);
    }
    return s;
  }
  // The bordered system and its adjoint: g' = -w·A' v (Govaerts), with
  // A' from the second variation of the flow in the direction of v's first
  // n components.
  const Eigen::Index N = e.A.rows();
  Mat B = Mat::Zero(N + 1, N + 1);
  B.topLeftCorner(N, N) = e.A;
  B.topRightCorner(N, 1) = b;
  B.bottomLeftCorner(1, N) = c.transpose();
  Vec r = Vec::Zero(N + 1);
  r[N] = 1.0;
  const Eigen::PartialPivLU<Mat> lu(B);
  const Vec v = lu.solve(r).head(N);
  const Vec w = Eigen::PartialPivLU<Mat>(B.transpose()).solve(r).head(N);
  auto mp = m.clone();
  mp->set_parameter(pn, u[n + 1]);
  mp->set_parameter(qn, u[n + 2]);
  const detail::SecondVariation sv =
      detail::second_variation(*mp, pn, qn, u.head(n), u[n], v.head(n), io);
  Vec fphi(n), fref(n);
  mp->rhs(0.0, e.phi, fphi);
  mp->rhs(0.0, x_ref, fref);
  Mat Jphi(n, n);
  mp->jacobian(0.0, e.phi, Jphi);
  Vec fp(n);

  s.J.topLeftCorner(n, n) = e.M - Mat::Identity(n, n);
  s.J.block(0, n, n, 1) = fphi;
  s.J.block(0, n + 1, n, 2) = sv.S;
  s.J.block(n, 0, 1, n) = fref.transpose();
  for (int k = 0; k < 2; ++k) {
    mp->parameter_derivative(k == 0 ? pn : qn, 0.0, x_ref, fp);
    s.J(n, n + 1 + k) = fp.dot(u.head(n) - x_ref);
  }
  const Vec w1 = w.head(n);
  const Vec JMv = Jphi * sv.y;  // ∂(M v)/∂T
  s.J.block(n + 1, 0, 1, n) = -(w1.transpose() * sv.H.leftCols(n));
  s.J(n + 1, n) = -w1.dot(JMv);
  s.J(n + 1, n + 1) = -w1.dot(sv.H.col(n));
  s.J(n + 1, n + 2) = -w1.dot(sv.H.col(n + 1));
  if (type != "PD") {
    // A = [[M - I, f(φ)], [f(x_ref)ᵀ, 0]]: the border column f(φ(x0, T; p, q))
    // and row f(x_ref; p, q) vary too.
    const double v2 = v[n], w2 = w[n];
    const Vec v1 = v.head(n);
    s.J.block(n + 1, 0, 1, n) -= v2 * (w1.transpose() * Jphi * e.M);
    s.J(n + 1, n) -= v2 * w1.dot(Jphi * fphi);
    for (int k = 0; k < 2; ++k) {
      const std::string& name = k == 0 ? pn : qn;
      mp->parameter_derivative(name, 0.0, e.phi, fp);
      s.J(n + 1, n + 1 + k) -= v2 * w1.dot(Jphi * sv.S.col(k) + fp);
      mp->parameter_derivative(name, 0.0, x_ref, fp);
      s.J(n + 1, n + 1 + k) -= w2 * fp.dot(v1);
    }
  }
  return s;
}

CycleCurve continue_cycle_curve(const Model& m, const CycleSpecialPoint& sp,
                                const CurveOptions& opts, const IntegratorOptions& io) {
  if (opts.type != "LPC" && opts.type != "PD")
    throw InputError(fmt::format("cycle curve type '{}' is not one of: LPC, PD", opts.type));
  if (sp.type != opts.type)
    throw InputError(fmt::format("the start is a {} point, not {}", sp.type, opts.type));
  const int n = m.dim();
  const std::string &pn = opts.parameter, &qn = opts.vary;
  CycleCurve cv;
  cv.type = opts.type;
  cv.parameter = pn;
  cv.vary = qn;
  const double q0 = m.parameter(qn);
  const double sigma = std::max(std::abs(opts.target - q0) / 10.0, 1e-12);
  Vec D = Vec::Ones(n + 3);
  D[n + 1] = D[n + 2] = 1.0 / sigma;
  // Along an LPC curve the first parameter moves several times as far as
  // the second: steps of 0.5 in the scaled arclength took 330 points from
  // w0 = 190 to 260, steps of 4 took 63 to the same accuracy at w0 = 250.
  const double ds_max = opts.ds_max > 0 ? opts.ds_max : 2.0;
  const double ds_min = opts.ds_min > 0 ? opts.ds_min : ds_max * 1e-8;
  double ds = opts.ds > 0 ? opts.ds : 0.05;

  detail::ProgressShare share(q0, opts.target, opts.progress);
  Vec u(n + 3);
  u << sp.point.x0, sp.point.period, sp.point.p, q0;
  Vec x_ref = sp.point.x0;
  Vec b, c;
  try {
    const Eval e0 = evaluate(m, opts.type, pn, qn, u, x_ref,
                             Vec::Zero(opts.type == "PD" ? n : n + 1),
                             Vec::Zero(opts.type == "PD" ? n : n + 1), io);
    borders(e0.A, b, c);
  } catch (const NumericalError& e) {
    cv.failed = true;
    cv.status = std::string("start: ") + e.what();
    return cv;
  }

  // Newton on F = 0 and one more scalar row: the arclength condition
  // t·D(u - u_pred) = 0, or u_q = value when `fixed` is set.
  auto correct = [&](Vec& w, const Vec& t, const Vec& w_pred, std::optional<double> fixed,
                     CycleCurveSystem& sys, int& iters) -> bool {
    for (iters = 1; iters <= opts.newton_max_iterations; ++iters) {
      sys = cycle_curve_system(m, opts.type, pn, qn, w, x_ref, b, c, io, false);
      Mat H(n + 3, n + 3);
      Vec r(n + 3);
      H.topRows(n + 2) = sys.J;
      r.head(n + 2) = sys.F;
      if (fixed) {
        H.row(n + 2).setZero();
        H(n + 2, n + 2) = 1.0;
        r[n + 2] = w[n + 2] - *fixed;
      } else {
        H.row(n + 2) = (t.array() * D.array()).matrix().transpose();
        r[n + 2] = t.dot((D.array() * (w - w_pred).array()).matrix());
      }
      const Vec dw = Eigen::PartialPivLU<Mat>(H).solve(-r);
      if (!dw.allFinite()) return false;
      w += dw;
      if ((D.array() * dw.array()).abs().maxCoeff() <=
          opts.newton_tol * (1.0 + (D.array() * w.array()).abs().maxCoeff()))
        return true;
    }
    return false;
  };
  auto tangent_of = [&](const Mat& J, const Vec* prev) {
    // In the scaled unknowns D u, a unit vector of the kernel of J D^-1.
    Mat Js = J * D.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Mat> svd(Js, Eigen::ComputeFullV);
    Vec ts = svd.matrixV().col(n + 2);
    Vec t = (D.cwiseInverse().array() * ts.array()).matrix();  // du/ds
    if (prev) {
      if ((D.array() * t.array() * D.array() * prev->array()).sum() < 0) t = -t;
    } else if (t[n + 2] * (opts.target - q0) < 0) {
      t = -t;
    }
    return t;
  };
  auto record = [&](const Vec& w, const CycleCurveSystem& newton, const std::string& type) {
    // Newton's last system is that of the iterate before its last step: the
    // residual and the checks are those of the point written.
    CycleCurveSystem sys = newton;
    const Eval e = evaluate(m, opts.type, pn, qn, w, x_ref, b, c, io);
    sys.F = e.F;
    sys.J.topLeftCorner(n, n) = e.M - Mat::Identity(n, n);
    CycleCurvePoint pt;
    pt.x0 = w.head(n);
    pt.period = w[n];
    pt.p = w[n + 1];
    pt.q = w[n + 2];
    pt.residual = sys.F.head(n + 1).cwiseAbs().maxCoeff();
    pt.g = sys.F[n + 1];
    const Mat M = sys.J.topLeftCorner(n, n) + Mat::Identity(n, n);
    const Checks ch = multiplier_checks(opts.type, M);
    pt.trivial_distance = ch.trivial;
    pt.critical_distance = ch.critical;
    pt.tolerance = ch.tolerance;
    pt.type = type;
    cv.points.push_back(pt);
  };

  try {
    CycleCurveSystem sys;
    int iters = 0;
    if (!correct(u, Vec::Zero(n + 3), u, q0, sys, iters)) {
      cv.failed = true;
      cv.status = "the start did not converge on the shooting system";
      return cv;
    }
    record(u, sys, "EP");
    x_ref = u.head(n);
    sys = cycle_curve_system(m, opts.type, pn, qn, u, x_ref, b, c, io, false);
    Vec t = tangent_of(sys.J, nullptr);
    std::vector<double> marks = opts.at;
    while (static_cast<int>(cv.points.size()) < opts.max_points) {
      const Vec w_pred = u + ds * t;
      Vec w = w_pred;
      CycleCurveSystem s2;
      bool ok = false;
      try {
        ok = correct(w, t, w_pred, std::nullopt, s2, iters);
      } catch (const NumericalError&) {
        ok = false;
      } catch (const InputError&) {
        // A Newton iterate left the parameters' valid range (the model
        // refuses the value): a step too long, not bad input.
        ok = false;
      }
      Vec t2;
      if (ok) {
        t2 = tangent_of(s2.J, &t);
        const double cosang = (D.array() * t.array() * D.array() * t2.array()).sum() /
                              ((D.array() * t.array()).matrix().norm() *
                               (D.array() * t2.array()).matrix().norm());
        ok = std::acos(std::clamp(cosang, -1.0, 1.0)) <= opts.max_turn;
      }
      if (!ok) {
        ds /= 2;
        if (ds < ds_min) {
          cv.failed = true;
          cv.status = fmt::format("step size fell below {:.1e} at {} = {:.10g}", ds_min, qn, u[n + 2]);
          return cv;
        }
        continue;
      }
      // Requested values and the target crossed on this step.
      const double qa = u[n + 2], qb = w[n + 2];
      auto crossed = [&](double v) { return (qa - v) * (qb - v) < 0 || qb == v; };
      std::sort(marks.begin(), marks.end(), [&](double x, double y) {
        return std::abs(x - qa) < std::abs(y - qa);
      });
      for (auto it = marks.begin(); it != marks.end();) {
        if (!crossed(*it) || (crossed(opts.target) && std::abs(*it - qa) > std::abs(opts.target - qa))) {
          ++it;
          continue;
        }
        Vec wu = u + (w - u) * ((*it - qa) / (qb - qa));
        CycleCurveSystem su;
        if (correct(wu, t, wu, *it, su, iters)) record(wu, su, "UZ");
        it = marks.erase(it);
      }
      if (crossed(opts.target)) {
        Vec we = u + (w - u) * ((opts.target - qa) / (qb - qa));
        CycleCurveSystem se;
        if (!correct(we, t, we, opts.target, se, iters)) {
          cv.failed = true;
          cv.status = "the point at the target did not converge";
          return cv;
        }
        record(we, se, "EP");
        share.at(opts.target);
        cv.completed = true;
        cv.status = fmt::format("{} reached {}", qn, opts.target);
        return cv;
      }
      u = w;
      t = t2;
      record(u, s2, "");
      share.at(u[n + 2]);
      x_ref = u.head(n);
      borders(critical_matrix(opts.type, s2.J.topLeftCorner(n, n) + Mat::Identity(n, n),
                              s2.J.col(n).head(n), s2.J.row(n).head(n).transpose()),
              b, c);
      if (iters <= 5) ds = std::min(ds * 1.5, ds_max);
    }
    cv.status = fmt::format("{} points reached", opts.max_points);
  } catch (const NumericalError& e) {
    cv.failed = true;
    cv.status = e.what();
  }
  return cv;
}

}  // namespace stsp
