// Matrix-free shooting (Newton-GMRES) and leading Floquet multipliers
// (Arnoldi with Krylov-Schur restarts), both on monodromy-vector products.
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <complex>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/orbit/krylov_shooting.hpp"
#include "internal.hpp"

namespace stsp {

std::string shooting_path_name(ShootingPath p) {
  switch (p) {
    case ShootingPath::Auto: return "auto";
    case ShootingPath::Dense: return "dense";
    case ShootingPath::MatrixFree: return "matrix-free";
  }
  return "?";
}

ShootingPath parse_shooting_path(const std::string& s) {
  if (s == "auto") return ShootingPath::Auto;
  if (s == "dense") return ShootingPath::Dense;
  if (s == "matrix-free") return ShootingPath::MatrixFree;
  throw InputError(fmt::format("shooting path '{}' must be auto, dense or matrix-free", s));
}

ShootingPath resolve_shooting_path(ShootingPath p, int dim) {
  if (p != ShootingPath::Auto) return p;
  return dim >= kMatrixFreeFromDim ? ShootingPath::MatrixFree : ShootingPath::Dense;
}

void KrylovOptions::validate(int dim) const {
  if (leading < 1 || leading > dim)
    throw InputError(fmt::format("leading multipliers = {} must lie in 1..{} (the state dimension)",
                                 leading, dim));
  if (gmres_restart < 1)
    throw InputError(fmt::format("GMRES restart = {} must be >= 1", gmres_restart));
  if (gmres_max_products < 1)
    throw InputError(fmt::format("GMRES products = {} must be >= 1", gmres_max_products));
  if (arnoldi_dim != 0 && arnoldi_dim < leading + 1 && arnoldi_dim < dim)
    throw InputError(fmt::format("Arnoldi dimension = {} must exceed the {} leading multipliers",
                                 arnoldi_dim, leading));
  if (arnoldi_restarts < 0)
    throw InputError(fmt::format("Arnoldi restarts = {} must be >= 0", arnoldi_restarts));
  if (!(eigen_tolerance > 0))
    throw InputError(fmt::format("eigen tolerance = {} must be > 0", eigen_tolerance));
}

namespace {

// A fixed, well-spread start vector: the results do not depend on a seed.
Vec spread_vector(int n, double phase) {
  Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = std::sin(12.9898 * (i + 1) + phase) + 0.5 * std::cos(3.1 * i);
  return v;
}

// w orthogonalised against the first cols columns of V (Gram-Schmidt twice:
// one pass loses orthogonality when w lies nearly in their span); the
// coefficients are added to h.
void orthogonalise(const Mat& V, int cols, Vec& w, double* h) {
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < cols; ++i) {
      const double c = V.col(i).dot(w);
      if (h) h[i] += c;
      w -= c * V.col(i);
    }
}

// Monodromy-vector products on the state's own steps (ErrorControl::State),
// so that M v is exactly linear in v: the step sequence depends on x0 alone.
class MonodromyProduct {
 public:
  MonodromyProduct(const Model& m, const IntegratorOptions& o)
      : flow_(m, VariationalFlowOptions(o, ErrorControl::State)), v_(m.dim(), 1) {}
  void at(ConstVecRef x0, double period) {
    x0_ = x0;
    period_ = period;
  }
  // The end point of the state alone.
  const Vec& end() {
    flow_.reset(0.0, x0_, Mat(x0_.size(), 0));
    flow_.advance(period_);
    return flow_.state();
  }
  Vec apply(ConstVecRef v) {
    v_.col(0) = v;
    flow_.reset(0.0, x0_, v_);
    flow_.advance(period_);
    ++products_;
    return flow_.tangents().col(0);
  }
  long products() const { return products_; }
  long steps() const { return flow_.stats().steps; }

 private:
  VariationalFlow flow_;
  Mat v_;
  Vec x0_;
  double period_ = 0;
  long products_ = 0;
};

// Restarted GMRES for A x = b from x = 0 until |b - A x| <= tol; returns
// false when max_products products did not get there.
template <class Op>
bool gmres(Op&& A, const Vec& b, Vec& x, double tol, int restart, int max_products) {
  const Eigen::Index n = b.size();
  x.setZero(n);
  Vec r = b;
  double beta = r.norm();
  int used = 0;
  while (beta > tol) {
    if (used >= max_products) return false;
    const int m = std::min(restart, max_products - used);
    Mat V(n, m + 1), H = Mat::Zero(m + 1, m);
    Vec cs(m), sn(m), g = Vec::Zero(m + 1);
    V.col(0) = r / beta;
    g[0] = beta;
    int j = 0;
    while (j < m) {
      Vec w = A(V.col(j));
      ++used;
      orthogonalise(V, j + 1, w, H.col(j).data());
      const double h = w.norm();
      H(j + 1, j) = h;
      if (h > 0) V.col(j + 1) = w / h;
      for (int i = 0; i < j; ++i) {
        const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
        H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double d = std::hypot(H(j, j), H(j + 1, j));
      cs[j] = d > 0 ? H(j, j) / d : 1.0;
      sn[j] = d > 0 ? H(j + 1, j) / d : 0.0;
      H(j, j) = d;
      H(j + 1, j) = 0;
      g[j + 1] = -sn[j] * g[j];
      g[j] *= cs[j];
      ++j;
      if (std::abs(g[j]) <= tol || h == 0) break;
    }
    const Vec y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    x += V.leftCols(j) * y;
    // The true residual: the recurrence's estimate drifts over restarts.
    r = b - A(x);
    ++used;
    beta = r.norm();
  }
  return true;
}

}  // namespace

ShootingResult shoot_matrix_free(const Model& m, ConstVecRef x0, double period,
                                 const ShootingOptions& o, const KrylovOptions& k) {
  o.validate();
  const int n = m.dim();
  k.validate(n);
  if (o.segments != 1)
    throw InputError(fmt::format("matrix-free shooting takes 1 segment, not {}", o.segments));
  if (!o.parameter.empty())
    throw InputError("matrix-free shooting has no parameter derivative (parameter '" +
                     o.parameter + "')");
  if (!(std::isfinite(period) && period > 0))
    throw InputError(fmt::format("period guess {} must be > 0", period));
  m.check_state(x0, "orbit guess");
  Vec f(n);
  m.rhs(0.0, x0, f);
  if (f.norm() == 0)
    throw NumericalError("orbit guess is an equilibrium (f(x0) = 0): no phase condition");

  ShootingResult res;
  res.path = "matrix-free";
  res.anchor_point = x0;
  res.anchor_normal = f / f.norm();
  const Vec& nu = res.anchor_normal;
  res.tolerance_used = o.tolerance * (1.0 + x0.lpNorm<Eigen::Infinity>());
  const double lo = period / (1.0 + o.max_period_change), hi = period * (1.0 + o.max_period_change);
  MonodromyProduct M(m, o.integrator);
  Vec x = x0, r(n + 1), end(n), fe(n);
  double T = period;
  // r(x, T) = (φ(x, T) - x, ν·(x - x0)), the dense path's residual.
  auto residual = [&](const Vec& xs, double Ts, Vec& out) {
    M.at(xs, Ts);
    end = M.end();
    out.head(n) = end - xs;
    out[n] = nu.dot(xs - x0);
    ++res.evaluations;
  };
  auto finish = [&](std::string why) {
    res.states = x;
    res.period = T;
    res.steps = M.steps();
    res.products = M.products();
    res.message = std::move(why);
    return res;
  };
  try {
    residual(x, T, r);
  } catch (const NumericalError& e) {
    return finish(fmt::format("shooting failed: {}", e.what()));
  }
  res.termination = "NO_CONVERGENCE";
  for (;;) {
    res.residual_norm = r.norm();
    if (!std::isfinite(res.residual_norm)) return finish("shooting failed: non-finite residual");
    if (res.residual_norm <= res.tolerance_used) break;
    if (res.iterations >= o.max_iterations)
      return finish(fmt::format("no convergence: residual {:.3g} > tolerance {:.3g} after {} "
                                "Newton-Krylov iterations",
                                res.residual_norm, res.tolerance_used, res.iterations));
    ++res.iterations;
    // Newton step J dz = -r with J dz = ((M - I) dx + f(φ) dT, ν·dx); the
    // linear tolerance tightens with the residual (inexact Newton).
    m.rhs(0.0, end, fe);
    M.at(x, T);
    auto J = [&](ConstVecRef dz) {
      Vec out(n + 1);
      out.head(n) = M.apply(dz.head(n)) - dz.head(n) + fe * dz[n];
      out[n] = nu.dot(dz.head(n));
      return out;
    };
    Vec dz;
    const double lin_tol = std::max(1e-6 * res.residual_norm, 1e-2 * res.tolerance_used);
    bool solved = false;
    try {
      solved = gmres(J, Vec(-r), dz, lin_tol, k.gmres_restart, k.gmres_max_products);
    } catch (const NumericalError& e) {
      return finish(fmt::format("shooting failed in a monodromy product: {}", e.what()));
    }
    if (!solved)
      return finish(fmt::format("GMRES did not reach {:.3g} in {} products (Newton step {})",
                                lin_tol, k.gmres_max_products, res.iterations));
    // Backtracking: a full step unless it does not reduce |r|.
    bool accepted = false;
    Vec r_try(n + 1);
    for (double lambda = 1.0; lambda >= 1.0 / 256; lambda *= 0.5) {
      const Vec x_try = x + lambda * dz.head(n);
      const double T_try = T + lambda * dz[n];
      if (!(T_try > 0.5 * lo && T_try < 2.0 * hi)) continue;
      try {
        residual(x_try, T_try, r_try);
      } catch (const NumericalError&) {
        continue;
      }
      if (std::isfinite(r_try.norm()) && r_try.norm() < res.residual_norm) {
        x = x_try;
        T = T_try;
        r = r_try;
        accepted = true;
        break;
      }
    }
    if (!accepted)
      return finish(fmt::format("shooting failed: no Newton step reduces the residual {:.3g}",
                                res.residual_norm));
  }
  res.termination = "CONVERGENCE";
  if (T < lo || T > hi)
    return finish(fmt::format("period ran away: {:.6g} from the guess {:.6g}", T, period));
  m.rhs(0.0, x, f);
  if (f.lpNorm<Eigen::Infinity>() < o.min_speed * (1.0 + x.lpNorm<Eigen::Infinity>()))
    return finish(fmt::format("collapsed onto an equilibrium: |f(x0)| = {:.3g}",
                              f.lpNorm<Eigen::Infinity>()));
  res.converged = true;
  return finish("converged");
}

namespace {

// An orthonormal real basis U (m x p) of H's invariant subspace belonging to
// its p eigenvalues of largest modulus, p raised by one where the cut would
// split a complex-conjugate pair. From the complex Schur form, reordered by
// swapping neighbouring diagonal entries (a unitary rotation each), so the
// basis stays well-conditioned where eigenvectors are not (clusters,
// Jordan blocks); the real span of the leading Schur vectors' real and
// imaginary parts is the real invariant subspace of a conjugation-closed set.
Mat leading_invariant_basis(const Mat& H, int& p) {
  using C = std::complex<double>;
  const Eigen::Index m = H.rows();
  Eigen::ComplexSchur<Mat> cs(H, true);
  if (cs.info() != Eigen::Success) throw NumericalError("Krylov-Schur: Schur form failed");
  Eigen::MatrixXcd T = cs.matrixT(), Q = cs.matrixU();
  std::vector<int> order(static_cast<std::size_t>(m));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return eigenvalue_before(std::abs(T(a, a)), T(a, a).imag(), std::abs(T(b, b)), T(b, b).imag());
  });
  if (p < m) {
    const C last = T(order[static_cast<std::size_t>(p - 1)], order[static_cast<std::size_t>(p - 1)]);
    const C next = T(order[static_cast<std::size_t>(p)], order[static_cast<std::size_t>(p)]);
    if (last.imag() != 0 && std::abs(next - std::conj(last)) <= 1e-10 * std::abs(last)) ++p;
  }
  std::vector<char> wanted(static_cast<std::size_t>(m), 0);
  for (int i = 0; i < p; ++i) wanted[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = 1;
  // Bubble every wanted entry up to the first free place.
  int placed = 0;
  for (Eigen::Index k = 0; k < m && placed < p; ++k) {
    if (!wanted[static_cast<std::size_t>(k)]) continue;
    for (Eigen::Index j = k; j > placed; --j) {
      // Swap diagonal entries j-1 and j: the first column of the rotation
      // is T's eigenvector for T(j, j) in the 2 x 2 block.
      const C a = T(j - 1, j - 1), b = T(j - 1, j), c = T(j, j);
      const C x1 = b, x2 = c - a;
      const double r = std::hypot(std::abs(x1), std::abs(x2));
      if (r == 0) continue;  // equal entries: nothing to swap
      const C g1 = x1 / r, g2 = x2 / r;
      // G = [g1, -conj(g2); g2, conj(g1)]: T <- G^H T G, Q <- Q G.
      for (Eigen::Index col = 0; col < m; ++col) {
        const C t1 = T(j - 1, col), t2 = T(j, col);
        T(j - 1, col) = std::conj(g1) * t1 + std::conj(g2) * t2;
        T(j, col) = -g2 * t1 + g1 * t2;
      }
      for (Eigen::Index row = 0; row < m; ++row) {
        const C t1 = T(row, j - 1), t2 = T(row, j);
        T(row, j - 1) = t1 * g1 + t2 * g2;
        T(row, j) = -t1 * std::conj(g2) + t2 * std::conj(g1);
        const C q1 = Q(row, j - 1), q2 = Q(row, j);
        Q(row, j - 1) = q1 * g1 + q2 * g2;
        Q(row, j) = -q1 * std::conj(g2) + q2 * std::conj(g1);
      }
      T(j, j - 1) = 0;
    }
    wanted[static_cast<std::size_t>(k)] = 0;
    ++placed;
  }
  Mat W(m, 2 * p);
  W << Q.leftCols(p).real(), Q.leftCols(p).imag();
  Eigen::ColPivHouseholderQR<Mat> qr(W);
  return Mat(qr.householderQ()).leftCols(p);
}

}  // namespace

FloquetResult leading_floquet(const Model& m, ConstVecRef x0, double period,
                              const IntegratorOptions& integrator, const KrylovOptions& k,
                              double marginal_band) {
  const int n = m.dim();
  k.validate(n);
  const int want = k.leading;
  const int dim = std::min(n, k.arnoldi_dim > 0 ? k.arnoldi_dim : std::max(2 * want + 10, 24));
  MonodromyProduct M(m, integrator);
  M.at(x0, period);
  Eigen::VectorXcd theta;
  Eigen::MatrixXcd Y;  // the wanted Ritz vectors, unit length
  Vec resid;
  const double tiny = 1e-13;
  int fresh = 0;
  double dropped = 0;  // the largest |w| replaced by a fresh direction
  // A Krylov decomposition M V_k = V_k H_k + v_{k+1} b^T, grown by Arnoldi
  // steps to k = dim and restarted on the invariant subspace of the wanted
  // Ritz values (Stewart's Krylov-Schur): a restart keeps that subspace
  // whole instead of squeezing it into one start vector, so each cycle
  // costs only the dim - kept new products.
  Mat V(n, dim + 1), H = Mat::Zero(dim + 1, dim);
  {
    const Vec start = spread_vector(n, 0.0);
    V.col(0) = start / start.norm();
  }
  int kept = 0;
  for (int cycle = 0;; ++cycle) {
    for (int j = kept; j < dim; ++j) {
      Vec w = M.apply(V.col(j));
      const double scale = w.norm();
      orthogonalise(V, j + 1, w, H.col(j).data());
      double h = w.norm();
      if (j + 1 < n && h <= tiny * std::max(1.0, scale)) {
        // An invariant subspace: continue the basis with a fresh direction
        // (subdiagonal 0, so the Krylov relation stays exact).
        dropped = std::max(dropped, h);
        w = spread_vector(n, 1.0 + fresh++);
        orthogonalise(V, j + 1, w, nullptr);
        V.col(j + 1) = w / w.norm();
        h = 0;
      } else if (j + 1 < V.cols()) {
        V.col(j + 1) = h > 0 ? Vec(w / h) : Vec::Zero(n);
      }
      H(j + 1, j) = h;
    }
    const Mat Hk = H.topLeftCorner(dim, dim);
    Eigen::EigenSolver<Mat> es(Hk, true);
    if (es.info() != Eigen::Success) throw NumericalError("Arnoldi: Hessenberg eigenvalues failed");
    const Eigen::VectorXcd ev = es.eigenvalues();
    std::vector<int> idx(static_cast<std::size_t>(dim));
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
      return eigenvalue_before(std::abs(ev[a]), ev[a].imag(), std::abs(ev[b]), ev[b].imag());
    });
    theta.resize(want);
    Y.resize(n, want);
    resid.resize(want);
    // After a cycle's Arnoldi steps only the last column reaches v_{dim+1}.
    const double beta = dim < n ? H(dim, dim - 1) : 0.0;
    for (int i = 0; i < want; ++i) {
      const int s = idx[static_cast<std::size_t>(i)];
      const Eigen::VectorXcd sv = es.eigenvectors().col(s);
      theta[i] = ev[s];
      Y.col(i) = V.leftCols(dim).cast<std::complex<double>>() * sv;
      const double len = Y.col(i).norm();
      Y.col(i) /= len;
      // The dropped remainders are part of the residual of every pair.
      resid[i] = std::abs(beta) * std::abs(sv[dim - 1]) / sv.norm() + dropped;
    }
    if (resid.maxCoeff() <= k.eigen_tolerance) break;
    if (cycle >= k.arnoldi_restarts || dim == n)
      throw NumericalError(fmt::format("Arnoldi: the {} leading Ritz pairs reached a residual of "
                                       "{:.3g} > {:.3g} after {} restarts",
                                       want, resid.maxCoeff(), k.eigen_tolerance, cycle));
    // Keep the wanted pairs and half of the rest of the space.
    kept = std::min(std::max(want + 1, (dim + want) / 2), dim - 2);
    const Mat U = leading_invariant_basis(Hk, kept);
    const Mat S = U.transpose() * Hk * U;
    const Eigen::RowVectorXd b = beta * U.row(dim - 1);
    const Mat Vk = V.leftCols(dim) * U;
    const Vec next = V.col(dim);
    V.leftCols(kept) = Vk;
    V.col(kept) = next;
    H.setZero();
    H.topLeftCorner(kept, kept) = S;
    H.row(kept).head(kept) = b;
  }

  FloquetResult r;
  r.method = "Arnoldi";
  r.multipliers = theta;
  r.modulus.resize(want);
  r.argument.resize(want);
  r.exponents.resize(want);
  for (int i = 0; i < want; ++i) {
    r.modulus[i] = std::abs(theta[i]);
    r.argument[i] = std::arg(theta[i]);
    r.exponents[i] = std::log(r.modulus[i]) / period;
  }
  r.ritz_residual = resid.maxCoeff();
  detail::classify_multipliers(r, marginal_band);
  Vec f(n);
  m.rhs(0.0, x0, f);
  const double fnorm = f.norm();
  if (fnorm > 0) {
    const Eigen::VectorXcd y = Y.col(r.trivial);
    r.trivial_alignment = std::abs(y.dot(f.cast<std::complex<double>>())) / fnorm;
    r.flow_invariance = (M.apply(f) - f).norm() / fnorm;
  } else {
    r.flow_invariance = INFINITY;
  }
  r.products = M.products();
  return r;
}

}  // namespace stsp
