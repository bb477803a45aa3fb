#include "stsp/continuation/cycle_curve.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <utility>
#include <vector>

#include "stsp/core/error.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/orbit/periodic_qr.hpp"
#include "arclength.hpp"
#include "roots.hpp"
#include "second_variation.hpp"

namespace stsp {

namespace {

struct Flow {
  Vec phi;
  Mat M;  // empty when the tangents were not asked for
  std::vector<Mat> factors;  // M's factors over the period (for the periodic QR)
};

Flow flow(const Model& base, const std::string& pn, const std::string& qn, ConstVecRef u,
          const IntegratorOptions& io, bool tangents) {
  const int n = base.dim();
  auto m = base.clone();
  m->set_parameter(pn, u[n + 1]);
  m->set_parameter(qn, u[n + 2]);
  VariationalFlow fl(*m, VariationalFlowOptions(io));
  fl.reset(0.0, u.head(n), tangents ? Mat(Mat::Identity(n, n)) : Mat(n, 0));
  Flow out;
  fl.advance(u[n], tangents ? &out.factors : nullptr);
  out.phi = fl.state();
  if (tangents) out.M = fl.tangents();
  return out;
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

// The matrix whose singularity is the bifurcation; for NS, of rank n - 2
// where M has the pair kappa +- i sqrt(1 - kappa^2) (its kernel the pair's
// real invariant plane).
Mat critical_matrix(const std::string& type, const Mat& M, const Vec& fphi, const Vec& fref,
                    double kappa) {
  const Eigen::Index n = M.rows();
  if (type == "PD") return M + Mat::Identity(n, n);
  if (type == "NS") return M * M - 2.0 * kappa * M + Mat::Identity(n, n);
  Mat A = Mat::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = M - Mat::Identity(n, n);
  A.topRightCorner(n, 1) = fphi;
  A.bottomLeftCorner(1, n) = fref.transpose();
  return A;
}

// [[A, b], [cᵀ, 0]] with k border columns (1; NS: 2).
Mat bordered(const Mat& A, const Mat& b, const Mat& c) {
  const Eigen::Index N = A.rows(), k = b.cols();
  Mat B = Mat::Zero(N + k, N + k);
  B.topLeftCorner(N, N) = A;
  B.topRightCorner(N, k) = b;
  B.bottomLeftCorner(k, N) = c.transpose();
  return B;
}

Mat unit_rhs(Eigen::Index N, Eigen::Index k) {
  Mat r = Mat::Zero(N + k, k);
  r.bottomRows(k).setIdentity();
  return r;
}

// Solves B X = [0; I_k]; for k = 1 with a vector right-hand side, which
// Eigen solves with other kernels than a one-column matrix (the LPC and PD
// curves keep their arithmetic).
Mat solve_unit(const Mat& B, Eigen::Index N, Eigen::Index k) {
  const Eigen::PartialPivLU<Mat> lu(B);
  if (k > 1) return lu.solve(unit_rhs(N, k));
  Vec r = Vec::Zero(N + 1);
  r[N] = 1.0;
  return Mat(lu.solve(r));
}

// The k x k block G of the bordered solution, column-major.
Vec bordered_g(const Mat& A, const Mat& b, const Mat& c) {
  const Eigen::Index N = A.rows(), k = b.cols();
  const Mat G = solve_unit(bordered(A, b, c), N, k).bottomRows(k);
  return Eigen::Map<const Vec>(G.data(), k * k);
}

// The unknowns (x0, T, p, q), and kappa for NS.
int unknowns(const std::string& type, int n) { return type == "NS" ? n + 4 : n + 3; }
int border_columns(const std::string& type) { return type == "NS" ? 2 : 1; }

struct Eval {
  Vec F;
  Mat M, A;
  Vec phi;
  std::vector<Mat> factors;
};

Eval evaluate(const Model& m, const std::string& type, const std::string& pn,
              const std::string& qn, ConstVecRef u, ConstVecRef x_ref, const Mat& b,
              const Mat& c, const IntegratorOptions& io) {
  const int n = m.dim();
  Flow fl = flow(m, pn, qn, u, io, true);
  const Vec fref = rhs_at(m, pn, qn, u, x_ref);
  const Vec fphi = rhs_at(m, pn, qn, u, fl.phi);
  Eval e;
  const Eigen::Index k = b.cols();
  e.F.resize(n + 1 + k * k);
  e.F.head(n) = fl.phi - u.head(n);
  e.F[n] = fref.dot(u.head(n) - x_ref);
  e.A = critical_matrix(type, fl.M, fphi, fref, type == "NS" ? u[n + 3] : 0.0);
  e.F.tail(k * k) = bordered_g(e.A, b, c);
  e.M = std::move(fl.M);
  e.phi = std::move(fl.phi);
  e.factors = std::move(fl.factors);
  return e;
}

double fd_step(double v) { return 1e-6 * (1.0 + std::abs(v)); }

// The multipliers of one point, from the periodic QR of the flow's factors,
// with the critical ones (LPC: the two nearest 1; PD: the one nearest 1 and
// the one nearest -1) told apart from the rest.
struct Multipliers {
  Eigen::VectorXcd mu;            // by decreasing modulus
  Vec log_modulus, argument;
  std::vector<int> rest;          // indices of the noncritical ones, in mu's order
  double trivial = 0, critical = 0, tolerance = 0;
  double kappa = NAN;             // NS: the curve's unknown κ at this point
};

// The largest corrector step, in the scaled unknowns, relative to the
// arclength step (as the equilibrium curves take it).
constexpr double kMaxCorrection = 0.3;

// The check bounds: a simple multiplier is as accurate as the trivial one;
// a Jordan block splits by the square root of the monodromy's error.
constexpr double kPdFloor = 1e-7, kPdFactor = 100.0;
constexpr double kLpcFloor = 1e-4, kLpcFactor = 100.0;

// Indices of mu by increasing distance from c.
std::vector<int> nearest_to(const Eigen::VectorXcd& mu, double c) {
  std::vector<int> idx(static_cast<std::size_t>(mu.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return std::abs(mu[a] - c) < std::abs(mu[b] - c); });
  return idx;
}

Multipliers multipliers_of(const std::string& type, const std::vector<Mat>& factors,
                          double kappa) {
  const PeriodicEigenvalues pe = periodic_eigenvalues(factors);
  Multipliers r;
  r.mu = pe.values;
  r.log_modulus = pe.log_modulus;
  r.argument = pe.argument;
  const auto N = static_cast<int>(r.mu.size());
  const std::vector<int> by1 = nearest_to(r.mu, 1.0);
  std::vector<int> critical;
  if (type == "PD") {
    int m1 = -1;
    for (int i = 0; i < N; ++i)
      if (i != by1[0] && (m1 < 0 || std::abs(r.mu[i] + 1.0) < std::abs(r.mu[m1] + 1.0))) m1 = i;
    r.trivial = std::abs(r.mu[by1[0]] - 1.0);
    r.critical = std::abs(r.mu[m1] + 1.0);
    r.tolerance = std::max(kPdFloor, kPdFactor * r.trivial);
    critical = {by1[0], m1};
  } else if (type == "NS") {
    // The pair nearest the roots kappa +- i sqrt(1 - kappa^2) of the
    // defining matrix; simple multipliers, as accurate as the trivial one.
    // Where |kappa| > 1 the roots are real (a neutral saddle of the
    // Poincaré map) and the pair's distance from the circle shows it.
    const double im = std::sqrt(std::max(0.0, 1.0 - kappa * kappa));
    const double re = std::abs(kappa) > 1 ? std::sqrt(kappa * kappa - 1.0) : 0.0;
    const std::complex<double> r1(kappa + re, im), r2(kappa - re, -im);
    int i1 = -1, i2 = -1;
    for (int i = 0; i < N; ++i)
      if (i != by1[0] && (i1 < 0 || std::abs(r.mu[i] - r1) < std::abs(r.mu[i1] - r1))) i1 = i;
    for (int i = 0; i < N; ++i)
      if (i != by1[0] && i != i1 && (i2 < 0 || std::abs(r.mu[i] - r2) < std::abs(r.mu[i2] - r2)))
        i2 = i;
    // The defining condition on the pair itself, μ1 μ2 = 1 and μ1 + μ2 =
    // 2κ: both its modulus and its angle, and, as symmetric functions of
    // the pair, as accurate as the monodromy across the Jordan block at R2,
    // where the pair's members split by the square root of that.
    r.trivial = std::abs(r.mu[by1[0]] - 1.0);
    r.critical = std::max(std::abs(r.mu[i1] * r.mu[i2] - 1.0),
                          std::abs(r.mu[i1] + r.mu[i2] - 2.0 * kappa));
    r.kappa = kappa;
    r.tolerance = std::max(kPdFloor, kPdFactor * r.trivial);
    critical = {by1[0], i1, i2};
  } else {
    // At a fold the two multipliers at 1 form a Jordan block: an error e in
    // M splits them by about sqrt(e), while their mean stays accurate to e.
    const auto a = r.mu[by1[0]], b = r.mu[by1[1]];
    r.trivial = std::abs(0.5 * (a + b) - 1.0);
    r.critical = 0.5 * std::abs(a - b);
    r.tolerance = std::max(kLpcFloor, kLpcFactor * std::sqrt(r.trivial));
    critical = {by1[0], by1[1]};
  }
  for (int i = 0; i < N; ++i)
    if (std::find(critical.begin(), critical.end(), i) == critical.end()) r.rest.push_back(i);
  return r;
}

// A codimension-two point on a cycle curve where one more multiplier
// reaches c = +1 or -1, where `k - 1` critical multipliers sit already (LPC:
// two at +1; PD: one at +1 and one at -1). The test function is the real
// part of the mean of the k multipliers nearest c, minus c: the critical
// ones are exact, so it is (mu - c) / k for the one arriving, and a mean
// over a Jordan block is as accurate as the monodromy where the block's
// eigenvalues split by the square root of that.
struct Codim2Test {
  const char* type;
  double c;
  int k;
};

// Re of the mean of the k multipliers nearest c, minus c.
double mean_nearest(const Multipliers& mu, const Codim2Test& t) {
  const auto N = static_cast<int>(mu.mu.size());
  if (N < t.k) return NAN;
  const std::vector<int> idx = nearest_to(mu.mu, t.c);
  std::complex<double> sum = 0;
  for (int j = 0; j < t.k; ++j) sum += mu.mu[idx[static_cast<std::size_t>(j)]];
  return (sum / static_cast<double>(t.k)).real() - t.c;
}

// What changes sign: the mean above, or on NS curves κ - c, an unknown of
// the curve and smooth through the resonance, where the multipliers nearest
// c change places once the pair has split along the real axis.
double codim2_test(const Multipliers& mu, const Codim2Test& t) {
  if (std::isfinite(mu.kappa)) return mu.kappa - t.c;
  return mean_nearest(mu, t);
}

std::vector<Codim2Test> codim2_tests(const std::string& type) {
  // On NS curves the pair arriving at -1 together (kappa = -1): past it the
  // curve goes on as a neutral saddle of the Poincaré map (mu, 1/mu < 0),
  // as an H curve past a Bogdanov-Takens point. Its twin at +1 (R1, three
  // multipliers at 1) and the points where a third multiplier reaches +-1
  // are not met on the curves of the network followed (tests/continuation/
  // test_cycle_curves.cpp), so there is nothing to check them against.
  if (type == "NS") return {{"R2", -1.0, 2}};
  // Only the types the STSP network's curves meet, where a second method
  // checks them (tests/continuation/test_cycle_curves.cpp); a third
  // multiplier at +1 on an LPC curve (R1) is not among them.
  if (type == "PD") return {{"LPPD", 1.0, 2}, {"R2", -1.0, 2}};
  return {{"LPPD", -1.0, 1}};
}

// The singular vectors of A's k smallest singular values. For k = 2 the
// plane's basis is rotated to the previous one's (the orthogonal Procrustes
// factor): the two small singular values are nearly equal on an NS curve,
// so the SVD's basis of their plane is arbitrary from one point to the
// next, and so would be which entries of G make good equations.
void borders(const Mat& A, Mat& b, Mat& c) {
  Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Index k = b.cols();
  auto aligned = [k](Mat fresh, const Mat& old) {
    if (k < 2 || old.isZero(0.0)) return fresh;
    Eigen::JacobiSVD<Mat> p(fresh.transpose() * old, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return Mat(fresh * p.matrixU() * p.matrixV().transpose());
  };
  b = aligned(svd.matrixU().rightCols(k), b);
  c = aligned(svd.matrixV().rightCols(k), c);
}

}  // namespace

CycleCurveSystem cycle_curve_system(const Model& m, const std::string& type,
                                    const std::string& pn, const std::string& qn, ConstVecRef u,
                                    ConstVecRef x_ref, const Mat& b, const Mat& c,
                                    const IntegratorOptions& io, bool finite_differences) {
  const int n = m.dim();
  const int nu = unknowns(type, n);
  const Eigen::Index k = b.cols();
  const Eval e = evaluate(m, type, pn, qn, u, x_ref, b, c, io);
  CycleCurveSystem s;
  s.F = e.F;
  s.J = Mat::Zero(e.F.size(), nu);
  if (finite_differences) {
    for (int i = 0; i < nu; ++i) {
      Vec up = u, um = u;
      const double h = fd_step(u[i]);
      up[i] += h;
      um[i] -= h;
      s.J.col(i) = (evaluate(m, type, pn, qn, up, x_ref, b, c, io).F -
                    evaluate(m, type, pn, qn, um, x_ref, b, c, io).F) / (2 * h);
    }
    return s;
  }
  // The bordered system and its adjoint: G' = -Wᵀ A' V (Govaerts), with
  // A' from the second variation of the flow in the directions it needs.
  const Eigen::Index N = e.A.rows();
  const Mat B = bordered(e.A, b, c);
  const Mat V = solve_unit(B, N, k).topRows(N);
  const Mat W = solve_unit(B.transpose(), N, k).topRows(N);
  auto mp = m.clone();
  mp->set_parameter(pn, u[n + 1]);
  mp->set_parameter(qn, u[n + 2]);
  Vec fphi(n), fref(n);
  mp->rhs(0.0, e.phi, fphi);
  mp->rhs(0.0, x_ref, fref);
  Mat Jphi(n, n);
  mp->jacobian(0.0, e.phi, Jphi);
  Vec fp(n);
  auto periodicity_and_phase = [&](const Mat& S) {
    s.J.topLeftCorner(n, n) = e.M - Mat::Identity(n, n);
    s.J.block(0, n, n, 1) = fphi;
    s.J.block(0, n + 1, n, 2) = S;
    s.J.block(n, 0, 1, n) = fref.transpose();
    for (int j = 0; j < 2; ++j) {
      mp->parameter_derivative(j == 0 ? pn : qn, 0.0, x_ref, fp);
      s.J(n, n + 1 + j) = fp.dot(u.head(n) - x_ref);
    }
  };
  if (type == "NS") {
    // A = M² - 2κM + I: wᵀA'v = wᵀM'(Mv) + (Mᵀw - 2κw)ᵀM'v - 2κ' wᵀMv, so
    // M' is needed in the directions v_j and M v_j; ∂(M z)/∂T = J(φ) M z.
    const double kappa = u[n + 3];
    Mat Z(n, 4);
    Z << V, e.M * V;
    const detail::SecondVariations sv =
        detail::second_variations(*mp, pn, qn, u.head(n), u[n], Z, io);
    periodicity_and_phase(sv.S);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const Vec wi = W.col(i);
        const Vec ai = e.M.transpose() * wi - 2.0 * kappa * wi;
        const Eigen::Index row = n + 1 + i + 2 * j;  // G(i, j), column-major
        const Eigen::RowVectorXd d = -(wi.transpose() * sv.H[static_cast<std::size_t>(2 + j)] +
                                       ai.transpose() * sv.H[static_cast<std::size_t>(j)]);
        s.J.block(row, 0, 1, n) = d.head(n);
        s.J(row, n) = -(wi.dot(Jphi * sv.Y.col(2 + j)) + ai.dot(Jphi * sv.Y.col(j)));
        s.J(row, n + 1) = d[n];
        s.J(row, n + 2) = d[n + 1];
        s.J(row, n + 3) = 2.0 * wi.dot(sv.Y.col(j));
      }
    return s;
  }
  const Vec v = V.col(0), w = W.col(0);
  const detail::SecondVariation sv =
      detail::second_variation(*mp, pn, qn, u.head(n), u[n], v.head(n), io);
  periodicity_and_phase(sv.S);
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
    for (int j = 0; j < 2; ++j) {
      const std::string& name = j == 0 ? pn : qn;
      mp->parameter_derivative(name, 0.0, e.phi, fp);
      s.J(n + 1, n + 1 + j) -= v2 * w1.dot(Jphi * sv.S.col(j) + fp);
      mp->parameter_derivative(name, 0.0, x_ref, fp);
      s.J(n + 1, n + 1 + j) -= w2 * fp.dot(v1);
    }
  }
  return s;
}

CycleCurve continue_cycle_curve(const Model& m, const CycleSpecialPoint& sp,
                                const CurveOptions& opts, const IntegratorOptions& io) {
  if (opts.type != "LPC" && opts.type != "PD" && opts.type != "NS")
    throw InputError(fmt::format("cycle curve type '{}' is not one of: LPC, PD, NS", opts.type));
  if (sp.type != opts.type)
    throw InputError(fmt::format("the start is a {} point, not {}", sp.type, opts.type));
  const int n = m.dim();
  const int nu = unknowns(opts.type, n);
  const Eigen::Index k = border_columns(opts.type);
  const bool ns = opts.type == "NS";
  const std::string &pn = opts.parameter, &qn = opts.vary;
  CycleCurve cv;
  cv.type = opts.type;
  cv.parameter = pn;
  cv.vary = qn;
  const double q0 = m.parameter(qn);
  const double sigma = std::max(std::abs(opts.target - q0) / 10.0, 1e-12);
  Vec D = Vec::Ones(nu);
  D[n + 1] = D[n + 2] = 1.0 / sigma;
  // Along an LPC curve the first parameter moves several times as far as
  // the second: steps of 0.5 in the scaled arclength took 330 points from
  // w0 = 190 to 260, steps of 4 took 63 to the same accuracy at w0 = 250.
  const double ds_max = opts.ds_max > 0 ? opts.ds_max : 2.0;
  const double ds_min = opts.ds_min > 0 ? opts.ds_min : ds_max * 1e-8;
  double ds = opts.ds > 0 ? opts.ds : 0.05;

  detail::ProgressShare share(q0, opts.target, opts.progress);
  Vec u(nu);
  u.head(n + 3) << sp.point.x0, sp.point.period, sp.point.p, q0;
  // NS: κ = cos of the pair's angle, on the unit circle at the start.
  if (ns) u[n + 3] = std::cos(std::arg(sp.critical));
  Vec x_ref = sp.point.x0;
  const Eigen::Index nb = opts.type == "PD" || ns ? n : n + 1;
  Mat b = Mat::Zero(nb, k), c = Mat::Zero(nb, k);
  // The entries of G (column-major) that are the equations: all of it for
  // k = 1; for NS two of the four, where G is nearly a rotation-scaling of
  // the pair's distance from the roots, whose diagonal pair would make a
  // singular system: the pair whose rows leave the scaled Jacobian best
  // conditioned, chosen again at every accepted point.
  std::vector<Eigen::Index> g_rows;
  for (Eigen::Index i = 0; i < k * k; ++i) g_rows.push_back(i);
  auto select = [&](CycleCurveSystem full) {
    if (k == 1) return full;
    CycleCurveSystem s;
    s.F.resize(n + 1 + static_cast<Eigen::Index>(g_rows.size()));
    s.J.resize(s.F.size(), nu);
    s.F.head(n + 1) = full.F.head(n + 1);
    s.J.topRows(n + 1) = full.J.topRows(n + 1);
    for (std::size_t i = 0; i < g_rows.size(); ++i) {
      s.F[n + 1 + static_cast<Eigen::Index>(i)] = full.F[n + 1 + g_rows[i]];
      s.J.row(n + 1 + static_cast<Eigen::Index>(i)) = full.J.row(n + 1 + g_rows[i]);
    }
    return s;
  };
  auto choose_rows = [&](const CycleCurveSystem& full) {
    if (k == 1) return;
    double best = -1;
    std::vector<Eigen::Index> pick;
    for (Eigen::Index a = 0; a < 4; ++a)
      for (Eigen::Index e = a + 1; e < 4; ++e) {
        g_rows = {a, e};
        const Mat Js = select(full).J * D.cwiseInverse().asDiagonal();
        const double smin = Eigen::JacobiSVD<Mat>(Js).singularValues()[Js.rows() - 1];
        if (std::isfinite(smin) && smin > best) {
          best = smin;
          pick = g_rows;
        }
      }
    if (pick.empty()) throw NumericalError("NS system: no pair of G's entries gives a finite Jacobian");
    g_rows = pick;
  };
  CycleCurveSystem last_full;  // of the latest corrector iterate, all rows
  try {
    const Eval e0 = evaluate(m, opts.type, pn, qn, u, x_ref, b, c, io);
    borders(e0.A, b, c);
    if (ns) choose_rows(cycle_curve_system(m, opts.type, pn, qn, u, x_ref, b, c, io, false));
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
      last_full = cycle_curve_system(m, opts.type, pn, qn, w, x_ref, b, c, io, false);
      sys = select(last_full);
      Mat H(nu, nu);
      Vec r(nu);
      H.topRows(nu - 1) = sys.J;
      r.head(nu - 1) = sys.F;
      if (fixed) {
        H.row(nu - 1).setZero();
        H(nu - 1, n + 2) = 1.0;
        r[nu - 1] = w[n + 2] - *fixed;
      } else {
        H.row(nu - 1) = (t.array() * D.array()).matrix().transpose();
        r[nu - 1] = t.dot((D.array() * (w - w_pred).array()).matrix());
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
    Vec ts = svd.matrixV().col(nu - 1);
    Vec t = (D.cwiseInverse().array() * ts.array()).matrix();  // du/ds
    if (prev) {
      if ((D.array() * t.array() * D.array() * prev->array()).sum() < 0) t = -t;
    } else if (t[n + 2] * (opts.target - q0) < 0) {
      t = -t;
    }
    return t;
  };
  struct Probe {
    CycleCurvePoint pt;
    Multipliers mu;
  };
  auto probe_at = [&](const Vec& w, const std::string& type) {
    const Eval e = evaluate(m, opts.type, pn, qn, w, x_ref, b, c, io);
    Probe pr;
    CycleCurvePoint& pt = pr.pt;
    pt.x0 = w.head(n);
    pt.period = w[n];
    pt.p = w[n + 1];
    pt.q = w[n + 2];
    pt.residual = e.F.head(n + 1).cwiseAbs().maxCoeff();
    pt.g = e.F[n + 1 + g_rows[0]];
    for (const Eigen::Index i : g_rows)
      if (std::abs(e.F[n + 1 + i]) > std::abs(pt.g)) pt.g = e.F[n + 1 + i];
    if (ns) pt.kappa = w[n + 3];
    pr.mu = multipliers_of(opts.type, e.factors, ns ? w[n + 3] : 0.0);
    pt.trivial_distance = pr.mu.trivial;
    pt.critical_distance = pr.mu.critical;
    pt.tolerance = pr.mu.tolerance;
    pt.multipliers = pr.mu.mu;
    pt.type = type;
    return pr;
  };
  // Codimension-two points between the accepted point u (multipliers mu_a)
  // and the next one, ds along t from it (mu_b): a sign change of a test
  // function located by the Illinois secant along the arclength (each value
  // a corrected curve point), then reported only where the test function
  // is within its tolerance of zero (not where the nearest multipliers
  // changed places). Returns the rows with their arclength.
  auto detect = [&](const Vec& ua, const Multipliers& mu_a, const Vec& ta, double s_b,
                    const Multipliers& mu_b) {
    std::vector<std::pair<double, CycleCurvePoint>> rows;
    for (const Codim2Test& test : codim2_tests(opts.type)) {
      const double ga = codim2_test(mu_a, test), gb = codim2_test(mu_b, test);
      if (!std::isfinite(ga) || !std::isfinite(gb) || (ga > 0) == (gb > 0)) continue;
      std::optional<Probe> last;  // the probe of the latest value
      auto g = [&](double s) -> std::optional<double> {
        Vec w = ua + s * ta;
        const Vec w_pred = w;
        CycleCurveSystem sy;
        int its = 0;
        try {
          if (!correct(w, ta, w_pred, std::nullopt, sy, its)) return std::nullopt;
          last = probe_at(w, test.type);
        } catch (const NumericalError&) {
          return std::nullopt;
        } catch (const InputError&) {
          return std::nullopt;
        }
        return codim2_test(last->mu, test);
      };
      const auto root = detail::illinois(g, 0.0, ga, s_b, gb, 1e-11 * std::max(1.0, s_b), 0.0);
      std::optional<double> groot;
      if (root) groot = g(*root);
      if (!root || !groot) {
        cv.notes.push_back(fmt::format("a {} between {} = {:.10g} and {:.10g} could not be located",
                                       test.type, qn, ua[n + 2], ua[n + 2] + s_b * ta[n + 2]));
        continue;
      }
      CycleCurvePoint pt = last->pt;
      pt.check_name = test.c > 0 ? "mu - 1" : "mu + 1";
      pt.check = test.k * mean_nearest(last->mu, test);  // the arriving multipliers' distance from c
      // The monodromy's accuracy from the trivial multiplier where it is
      // simple: at the point itself it may sit in a Jordan block at 1.
      const double e = std::min({mu_a.trivial, mu_b.trivial, last->mu.trivial});
      pt.check_tolerance = std::max(kPdFloor, kPdFactor * e);
      // Where the arriving multiplier meets the critical one (R2: both at
      // -1), the critical one is half of a Jordan block: its own distance is
      // held to the bound of such a block, as on LPC curves.
      if ((opts.type == "PD" && test.c < 0) || ns)
        pt.tolerance = std::max(kLpcFloor, kLpcFactor * std::sqrt(e));
      if (!(std::abs(pt.check) <= pt.check_tolerance)) {
        cv.notes.push_back(fmt::format(
            "{} candidate near ({}, {}) = ({:.10g}, {:.10g}) not reported: |{}| = {:.2e} exceeds "
            "{:.1e}",
            test.type, pn, qn, pt.p, pt.q, pt.check_name, std::abs(pt.check), pt.check_tolerance));
        continue;
      }
      rows.emplace_back(*root, std::move(pt));
    }
    std::sort(rows.begin(), rows.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    return rows;
  };

  try {
    CycleCurveSystem sys;
    int iters = 0;
    if (!correct(u, Vec::Zero(nu), u, q0, sys, iters)) {
      cv.failed = true;
      cv.status = "the start did not converge on the shooting system";
      return cv;
    }
    Multipliers mu_prev;
    {
      Probe p0 = probe_at(u, "EP");
      mu_prev = p0.mu;
      cv.points.push_back(std::move(p0.pt));
    }
    x_ref = u.head(n);
    sys = select(cycle_curve_system(m, opts.type, pn, qn, u, x_ref, b, c, io, false));
    Vec t = tangent_of(sys.J, nullptr);
    std::vector<double> marks = opts.at;
    CycleCurveSystem step_full;  // all rows at the step's corrected point
    while (static_cast<int>(cv.points.size()) < opts.max_points) {
      const Vec w_pred = u + ds * t;
      Vec w = w_pred;
      CycleCurveSystem s2;
      bool ok = false;
      try {
        ok = correct(w, t, w_pred, std::nullopt, s2, iters);
        step_full = last_full;
      } catch (const NumericalError&) {
        ok = false;
      } catch (const InputError&) {
        // A Newton iterate left the parameters' valid range (the model
        // refuses the value): a step too long, not bad input.
        ok = false;
      }
      Vec t2;
      // A corrector that lands far from its predictor has found another
      // curve: where a multiplier reaches 1e6 the shooting system is
      // ill-conditioned enough for Newton to jump (the lower LPC's curve from
      // C1 in w0 jumped at w0 = 216.9 onto another fold of cycles 5 apart in
      // both parameters). Within the turn allowed, a true step's correction
      // is at most about ds * max_turn / 2.
      if (ok) ok = (D.array() * (w - w_pred).array()).matrix().norm() <= kMaxCorrection * ds;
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
      // Codimension-two points, requested values and the target crossed on
      // this step, written in the order of the second parameter.
      const int step_iters = iters;
      Probe pb = probe_at(w, "");
      const double qa = u[n + 2], qb = w[n + 2];
      auto crossed = [&](double v) { return (qa - v) * (qb - v) < 0 || qb == v; };
      const bool last = crossed(opts.target);
      auto beyond = [&](double q) { return last && std::abs(q - qa) > std::abs(opts.target - qa); };
      std::vector<CycleCurvePoint> rows;
      for (auto& [s_root, pt] : detect(u, mu_prev, t, ds, pb.mu))
        if (!beyond(pt.q)) rows.push_back(std::move(pt));
      for (auto it = marks.begin(); it != marks.end();) {
        if (!crossed(*it) || beyond(*it)) {
          ++it;
          continue;
        }
        Vec wu = u + (w - u) * ((*it - qa) / (qb - qa));
        CycleCurveSystem su;
        if (correct(wu, t, wu, *it, su, iters)) rows.push_back(probe_at(wu, "UZ").pt);
        it = marks.erase(it);
      }
      std::stable_sort(rows.begin(), rows.end(), [&](const auto& x, const auto& y) {
        return std::abs(x.q - qa) < std::abs(y.q - qa);
      });
      for (auto& r : rows) cv.points.push_back(std::move(r));
      if (last) {
        Vec we = u + (w - u) * ((opts.target - qa) / (qb - qa));
        CycleCurveSystem se;
        if (!correct(we, t, we, opts.target, se, iters)) {
          cv.failed = true;
          cv.status = "the point at the target did not converge";
          return cv;
        }
        cv.points.push_back(probe_at(we, "EP").pt);
        share.at(opts.target);
        cv.completed = true;
        cv.status = fmt::format("{} reached {}", qn, opts.target);
        return cv;
      }
      iters = step_iters;
      u = w;
      t = t2;
      mu_prev = pb.mu;
      cv.points.push_back(std::move(pb.pt));
      share.at(u[n + 2]);
      x_ref = u.head(n);
      borders(critical_matrix(opts.type, s2.J.topLeftCorner(n, n) + Mat::Identity(n, n),
                              s2.J.col(n).head(n), s2.J.row(n).head(n).transpose(),
                              ns ? u[n + 3] : 0.0),
              b, c);
      // The rows were formed with the old borders; the new ones are rotated
      // onto them, so which pair is well-conditioned carries over.
      choose_rows(step_full);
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
