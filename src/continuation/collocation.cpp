#include "collocation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <mutex>
#include <numbers>

#include "stsp/core/error.hpp"

namespace stsp::detail {

namespace {

GaussTableau make_tableau(int s) {
  GaussTableau g;
  g.s = s;
  g.c.resize(s);
  // Roots of the Legendre polynomial P_s on [-1, 1] by Newton from the
  // Chebyshev-like guesses, mapped to [0, 1].
  for (int i = 0; i < s; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (s + 0.5));
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= s; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = s == 1 ? x : p1, pm = s == 1 ? 1.0 : p0;
      const double dp = s * (x * pn - pm) / (x * x - 1.0);
      const double dx = pn / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    g.c[s - 1 - i] = 0.5 * (1.0 + x);
  }
  // Weights 2 / ((1 - x^2) P_s'(x)^2) on [-1, 1], halved for [0, 1].
  g.b.resize(s);
  for (int i = 0; i < s; ++i) {
    const double x = 2.0 * g.c[i] - 1.0;
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= s; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    const double pn = s == 1 ? x : p1, pm = s == 1 ? 1.0 : p0;
    const double dp = s * (x * pn - pm) / (x * x - 1.0);
    g.b[i] = 1.0 / ((1.0 - x * x) * dp * dp);
  }
  // ℓ_l in product form (no Vandermonde), integrated exactly by the rule itself.
  g.lead.resize(s);
  for (int l = 0; l < s; ++l) {
    double den = 1.0;
    for (int m = 0; m < s; ++m)
      if (m != l) den *= g.c[l] - g.c[m];
    g.lead[l] = 1.0 / den;
  }
  g.A.resize(s, s);
  Vec beta(s), ell(s);
  for (int k = 0; k < s; ++k) {
    g.basis(g.c[k], beta, ell);
    g.A.row(k) = beta.transpose();
  }
  return g;
}

}  // namespace

const GaussTableau& GaussTableau::get(int s) {
  if (s < 1 || s > 7) throw InputError(fmt::format("collocation degree {} must be in 1..7", s));
  static const std::array<GaussTableau, 7> tables = [] {
    std::array<GaussTableau, 7> t;
    for (int k = 1; k <= 7; ++k) t[static_cast<std::size_t>(k - 1)] = make_tableau(k);
    return t;
  }();
  return tables[static_cast<std::size_t>(s - 1)];
}

void GaussTableau::basis(double theta, VecRef beta, VecRef ell) const {
  auto lagrange = [&](int l, double t) {
    double v = 1.0;
    for (int m = 0; m < s; ++m)
      if (m != l) v *= (t - c[m]) / (c[l] - c[m]);
    return v;
  };
  for (int l = 0; l < s; ++l) {
    ell[l] = lagrange(l, theta);
    // ∫_0^θ ℓ_l: degree s - 1, exact with the s-point rule on [0, θ].
    double q = 0;
    for (int i = 0; i < s; ++i) q += b[i] * lagrange(l, theta * c[i]);
    beta[l] = theta * q;
  }
}

Vec Discrete::stage(const GaussTableau& g, int j, int k) const {
  const int s = g.s;
  Vec X = x.col(j);
  const double hj = h(j);
  for (int l = 0; l < s; ++l) X += hj * g.A(k, l) * K.col(j * s + l);
  return X;
}

void Discrete::eval(const GaussTableau& g, double t, VecRef y, VecRef dy) const {
  const int N = intervals(), s = g.s;
  int j = static_cast<int>(std::upper_bound(tau.data(), tau.data() + N + 1, t) - tau.data()) - 1;
  j = std::clamp(j, 0, N - 1);
  const double hj = h(j);
  const double theta = (t - tau[j]) / hj;
  Vec beta(s), ell(s);
  g.basis(theta, beta, ell);
  y = x.col(j);
  dy.setZero();
  for (int l = 0; l < s; ++l) {
    y += hj * beta[l] * K.col(j * s + l);
    dy += ell[l] * K.col(j * s + l);
  }
}

Discrete& Discrete::axpy(double a, const Discrete& o) {
  x += a * o.x;
  K += a * o.K;
  z += a * o.z;
  return *this;
}

Discrete Discrete::zero_like() const {
  Discrete d;
  d.tau = tau;
  d.x = Mat::Zero(x.rows(), x.cols());
  d.K = Mat::Zero(K.rows(), K.cols());
  d.z = Vec::Zero(z.size());
  return d;
}

double Discrete::max_abs() const {
  double m = 0;
  if (x.size()) m = std::max(m, x.lpNorm<Eigen::Infinity>());
  if (K.size()) m = std::max(m, K.lpNorm<Eigen::Infinity>());
  if (z.size()) m = std::max(m, z.lpNorm<Eigen::Infinity>());
  return m;
}

Mat quadrature_weights(const GaussTableau& g, const Discrete& mesh, const Mat& dir) {
  const int N = mesh.intervals(), s = g.s;
  Mat w = dir;
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < s; ++k) w.col(j * s + k) *= mesh.h(j) * g.b[k];
  return w;
}

double Residual::max_abs() const {
  return std::max(stage.lpNorm<Eigen::Infinity>(), step.lpNorm<Eigen::Infinity>());
}

bool collocation_residual(BvpField& f, const GaussTableau& g, const Discrete& U, Residual& r) {
  const int N = U.intervals(), s = g.s, d = U.dim();
  if (!f.prepare(U.z)) return false;
  r.stage.resize(d, N * s);
  r.step.resize(d, N);
  Mat W(d, d);
  f.wrap(U.z, W);
  Vec G(d);
  for (int j = 0; j < N; ++j) {
    const double hj = U.h(j);
    Vec xn = U.x.col(j);
    for (int k = 0; k < s; ++k) {
      f.value(U.stage(g, j, k), G);
      r.stage.col(j * s + k) = U.K.col(j * s + k) - G;
      xn += hj * g.b[k] * U.K.col(j * s + k);
    }
    r.step.col(j) = xn - (j + 1 < N ? Vec(U.x.col(j + 1)) : Vec(W * U.x.col(0)));
  }
  return r.stage.allFinite() && r.step.allFinite();
}

bool CollocationJacobian::factor(BvpField& f, const GaussTableau& g, const Discrete& U) {
  const int N = U.intervals(), s = g.s, d = U.dim(), nz = static_cast<int>(U.z.size());
  N_ = N;
  s_ = s;
  d_ = d;
  nz_ = nz;
  g_ = &g;
  tau_ = U.tau;
  if (!f.prepare(U.z)) return false;
  const int sd = s * d, c = d + nz;
  const auto n = static_cast<std::size_t>(N);
  lu_.resize(n);
  KK_.resize(n);
  SS_.resize(n);
  P_.resize(n);
  U_.resize(n);
  M_.resize(sd, sd);
  rhs_.resize(sd, c);
  Vec G(d), X(d);
  Mat Gy(d, d), Gz(d, nz);
  for (int j = 0; j < N; ++j) {
    const auto J = static_cast<std::size_t>(j);
    const double hj = U.h(j);
    M_.setIdentity();
    for (int k = 0; k < s; ++k) {
      X = U.x.col(j);
      for (int l = 0; l < s; ++l) X.noalias() += hj * g.A(k, l) * U.K.col(j * s + l);
      f.linear(X, G, Gy, Gz);
      for (int l = 0; l < s; ++l) M_.block(k * d, l * d, d, d).noalias() -= (hj * g.A(k, l)) * Gy;
      rhs_.block(k * d, 0, d, d) = Gy;
      rhs_.block(k * d, d, d, nz) = Gz;
    }
    if (!M_.allFinite() || !rhs_.allFinite()) return false;
    lu_[J].compute(M_);
    KK_[J].resize(sd, c);
    KK_[J].noalias() = lu_[J].solve(rhs_);
    // Stage values dX = [I 0] dx_j + h (A ⊗ I) dK, the step's derivative
    // [P U] = [I 0] + h (b^T ⊗ I) dK.
    SS_[J].setZero(sd, c);
    P_[J].setIdentity(d, d);
    U_[J].setZero(d, nz);
    for (int k = 0; k < s; ++k) {
      auto Sk = SS_[J].middleRows(k * d, d);
      Sk.leftCols(d).setIdentity();
      for (int l = 0; l < s; ++l) Sk.noalias() += (hj * g.A(k, l)) * KK_[J].middleRows(l * d, d);
      P_[J].noalias() += (hj * g.b[k]) * KK_[J].middleRows(k * d, d).leftCols(d);
      U_[J].noalias() += (hj * g.b[k]) * KK_[J].middleRows(k * d, d).rightCols(nz);
    }
    if (!P_[J].allFinite() || !U_[J].allFinite()) return false;
  }
  Mat dW(d, nz);
  f.wrap_derivative(U.z, U.x.col(0), dW);
  U_[n - 1] -= dW;
  Mat W(d, d);
  f.wrap(U.z, W);
  return chain_.factor(P_, U_, W);
}

bool CyclicChain::factor(const std::vector<Mat>& P, const std::vector<Mat>& U, const Mat& W) {
  const int N = static_cast<int>(P.size()), d = static_cast<int>(W.rows());
  const int nz = U.empty() ? 0 : static_cast<int>(U.front().cols());
  N_ = N;
  d_ = d;
  nz_ = nz;
  W_ = W;
  auto Uk = [&](int k) { return U.empty() ? Mat(Mat::Zero(d, 0)) : U[static_cast<std::size_t>(k)]; };
  const auto M = static_cast<std::size_t>(std::max(0, N - 1));
  qr_.assign(M, Eigen::HouseholderQR<Mat>());
  S0_.resize(M);
  S1_.resize(M);
  Sz_.resize(M);
  Mat E = P[0], F = -Mat::Identity(d, d), Gr = Uk(0);
  Mat col(2 * d, d), rest(2 * d, 2 * d + nz);
  for (int k = 1; k < N; ++k) {
    const auto q = static_cast<std::size_t>(k - 1);
    col.topRows(d) = F;
    col.bottomRows(d) = P[static_cast<std::size_t>(k)];
    qr_[q].compute(col);
    rest.setZero();
    rest.block(0, 0, d, d) = E;
    rest.block(0, 2 * d, d, nz) = Gr;
    rest.block(d, d, d, d) = -Mat::Identity(d, d);
    rest.block(d, 2 * d, d, nz) = Uk(k);
    rest.applyOnTheLeft(qr_[q].householderQ().adjoint());
    const auto R = qr_[q].matrixQR().topLeftCorner(d, d).triangularView<Eigen::Upper>();
    S0_[q] = R.solve(rest.block(0, 0, d, d));
    S1_[q] = R.solve(rest.block(0, d, d, d));
    // Without globals (nz = 0) the block is empty, and a triangular solve
    // on an empty block binds a reference to its null data.
    if (nz > 0)
      Sz_[q] = R.solve(rest.block(0, 2 * d, d, nz));
    else
      Sz_[q].resize(d, 0);
    E = rest.block(d, 0, d, d);
    F = rest.block(d, d, d, d);
    Gr = rest.block(d, 2 * d, d, nz);
    if (!S0_[q].allFinite() || !S1_[q].allFinite() || !Sz_[q].allFinite()) return false;
  }
  Ef_ = E;
  Ff_ = F;
  Gf_ = Gr;
  return true;
}

bool CyclicChain::solve(const Mat& w, std::vector<Mat> C, Mat D, Vec e, Mat& x, Vec& z,
                        bool near_singular) const {
  const int N = N_, d = d_, nz = nz_;
  const int nb = static_cast<int>(e.size());
  if (nb != nz) throw std::logic_error("cyclic chain: side rows must match the globals");
  Mat rho(d, std::max(1, N));
  Vec run = w.col(0), v(2 * d);
  Mat B0 = C[0];
  Mat Ccur = N > 1 ? C[1] : Mat::Zero(nb, d);
  for (int k = 1; k < N; ++k) {
    const auto q = static_cast<std::size_t>(k - 1);
    v.head(d) = run;
    v.tail(d) = w.col(k);
    v.applyOnTheLeft(qr_[q].householderQ().adjoint());
    const auto R = qr_[q].matrixQR().topLeftCorner(d, d).triangularView<Eigen::Upper>();
    rho.col(k) = R.solve(v.head(d));
    run = v.tail(d);
    if (nb > 0) {
      B0 -= Ccur * S0_[q];
      D -= Ccur * Sz_[q];
      e -= Ccur * rho.col(k);
      Mat next = (k + 1 < N ? C[static_cast<std::size_t>(k + 1)] : Mat::Zero(nb, d)) - Ccur * S1_[q];
      Ccur = std::move(next);
    }
  }
  if (nb > 0) B0 += Ccur * W_;  // x_N = W x_0
  Mat A(d + nz, d + nz);
  A.topLeftCorner(d, d) = Ef_ + Ff_ * W_;
  A.topRightCorner(d, nz) = Gf_;
  A.bottomLeftCorner(nz, d) = B0;
  A.bottomRightCorner(nz, nz) = D;
  Vec b(d + nz);
  b.head(d) = run;
  b.tail(nz) = e;
  if (!A.allFinite() || !b.allFinite()) return false;
  Vec sol;
  if (near_singular) {
    Eigen::FullPivLU<Mat> lu(A);
    // Every nonzero pivot counts: the solution's growth along the near null
    // vector is the point of inverse iteration.
    lu.setThreshold(std::numeric_limits<double>::min());
    rcond_ = lu.rcond();
    sol = lu.solve(b);
    // An exactly singular pivot leaves a zero solution component; perturb.
    if (!sol.allFinite() || sol.norm() == 0) {
      Mat A2 = A;
      A2.diagonal().array() += 1e-14 * A.cwiseAbs().maxCoeff();
      sol = A2.partialPivLu().solve(b);
    }
  } else {
    Eigen::PartialPivLU<Mat> lu(A);
    rcond_ = lu.rcond();
    if (!(rcond_ > 1e-15)) return false;
    sol = lu.solve(b);
  }
  if (!sol.allFinite()) return false;
  x.resize(d, N);
  z = sol.tail(nz);
  x.col(0) = sol.head(d);
  Vec xnext = W_ * x.col(0);
  for (int k = N - 1; k >= 1; --k) {
    const auto q = static_cast<std::size_t>(k - 1);
    x.col(k) = rho.col(k) - S0_[q] * x.col(0) - S1_[q] * xnext - Sz_[q] * z;
    xnext = x.col(k);
  }
  return x.allFinite();
}

bool CollocationJacobian::solve(const Residual& r, const std::vector<SideRow>& rows,
                                Discrete& dU, bool near_singular) const {
  const int N = N_, s = s_, d = d_, nz = nz_, sd = s * d;
  const int nb = static_cast<int>(rows.size());
  if (nb != nz) throw std::logic_error("collocation solve: side rows must match the globals");
  const GaussTableau& g = *g_;
  // κ_j = M_j^{-1} (-r_stage_j), its stage values h (A ⊗ I) κ_j, and the
  // chain's right-hand sides w_j.
  Mat kappa(sd, N), kX(sd, N);
  Mat w(d, N);
  for (int j = 0; j < N; ++j) {
    const double hj = tau_[j + 1] - tau_[j];
    // The stage residuals of interval j are contiguous: d x s, column-major.
    const Eigen::Map<const Vec> rs(r.stage.data() + static_cast<Eigen::Index>(j) * sd, sd);
    kappa.col(j).noalias() = -lu_[static_cast<std::size_t>(j)].solve(rs);
    auto wj = w.col(j);
    wj = -r.step.col(j);
    for (int k = 0; k < s; ++k) {
      wj.noalias() -= hj * g.b[k] * kappa.col(j).segment(k * d, d);
      auto xk = kX.col(j).segment(k * d, d);
      xk.setZero();
      for (int l = 0; l < s; ++l) xk.noalias() += hj * g.A(k, l) * kappa.col(j).segment(l * d, d);
    }
  }
  // Side rows on the mesh values: C_j (nb x d), D (nb x nz), e (nb).
  std::vector<Mat> C(static_cast<std::size_t>(N), Mat::Zero(nb, d));
  Mat D(nb, nz);
  Vec e(nb);
  for (int i = 0; i < nb; ++i) {
    const SideRow& row = rows[static_cast<std::size_t>(i)];
    D.row(i) = row.glob.transpose();
    e[i] = -row.value;
    if (row.stage.size() == 0) continue;
    for (int j = 0; j < N; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const Eigen::Map<const Vec> c(row.stage.data() + static_cast<Eigen::Index>(j) * sd, sd);
      const Eigen::RowVectorXd cs = c.transpose() * SS_[J];
      C[J].row(i) = cs.head(d);
      D.row(i) += cs.tail(nz);
      e[i] -= c.dot(kX.col(j));
    }
  }
  Mat x;
  Vec z;
  if (!chain_.solve(w, std::move(C), std::move(D), std::move(e), x, z, near_singular)) return false;
  dU.tau = tau_;
  dU.x = std::move(x);
  dU.z = std::move(z);
  dU.K.resize(d, N * s);
  Vec xz(d + nz);
  xz.tail(nz) = dU.z;
  for (int j = 0; j < N; ++j) {
    xz.head(d) = dU.x.col(j);
    Eigen::Map<Vec> dK(dU.K.data() + static_cast<Eigen::Index>(j) * sd, sd);
    dK = kappa.col(j);
    dK.noalias() += KK_[static_cast<std::size_t>(j)] * xz;
  }
  return dU.x.allFinite() && dU.K.allFinite();
}

namespace {

// Per-interval density |y^(s+1)|^(1/(s+1)) (+ floor x mean) over the first dims components.
Vec mesh_density(const GaussTableau& g, const Discrete& U, int dims, const Mat& W, double floor) {
  const int N = U.intervals(), s = g.s;
  double fact = 1.0;
  for (int k = 2; k < s; ++k) fact *= k;  // (s - 1)!
  Mat Ds(dims, N);
  for (int j = 0; j < N; ++j) {
    Vec Dj = Vec::Zero(dims);
    for (int l = 0; l < s; ++l) Dj += g.lead[l] * U.K.col(j * s + l).head(dims);
    Ds.col(j) = Dj * fact * std::pow(U.h(j), 1 - s);
  }
  // Across the wrap the neighbour is W (or W^-1) times the other end's.
  const Mat Wd = W.topLeftCorner(dims, dims);
  const Vec after = Wd * Ds.col(0);
  const Vec before = Wd.transpose() * Ds.col(N - 1);  // W is a permutation
  Vec phi(N);
  for (int j = 0; j < N; ++j) {
    const int jl = (j + N - 1) % N, jr = (j + 1) % N;
    const Vec Dl = j == 0 ? before : Vec(Ds.col(jl));
    const Vec Dr = j == N - 1 ? after : Vec(Ds.col(jr));
    const double dl = (Ds.col(j) - Dl).norm() / (0.5 * (U.h(jl) + U.h(j)));
    const double dr = (Dr - Ds.col(j)).norm() / (0.5 * (U.h(j) + U.h(jr)));
    phi[j] = std::pow(0.5 * (dl + dr), 1.0 / (s + 1));
  }
  double mean = 0;
  for (int j = 0; j < N; ++j) mean += phi[j] * U.h(j);
  if (!(mean > 0) || !std::isfinite(mean)) return Vec::Ones(N);
  return phi.array() + floor * mean;
}

}  // namespace

Vec adapted_mesh(const GaussTableau& g, const Discrete& U, int dims, const Mat& W, int intervals,
                 double floor) {
  const int N = U.intervals();
  const int M = intervals > 0 ? intervals : N;
  const Vec phi = mesh_density(g, U, dims, W, floor);
  Vec cum(N + 1);
  cum[0] = 0;
  for (int j = 0; j < N; ++j) cum[j + 1] = cum[j] + phi[j] * U.h(j);
  Vec tau(M + 1);
  tau[0] = 0;
  tau[M] = 1;
  int j = 0;
  for (int i = 1; i < M; ++i) {
    const double target = cum[N] * i / M;
    while (j < N - 1 && cum[j + 1] < target) ++j;
    tau[i] = U.tau[j] + (target - cum[j]) / phi[j];
  }
  return tau;
}

double mesh_imbalance(const GaussTableau& g, const Discrete& U, int dims, const Mat& W,
                      double floor) {
  const int N = U.intervals();
  const Vec phi = mesh_density(g, U, dims, W, floor);
  double total = 0, worst = 0;
  for (int j = 0; j < N; ++j) {
    total += phi[j] * U.h(j);
    worst = std::max(worst, phi[j] * U.h(j));
  }
  return worst * N / total;
}

Discrete remesh(const GaussTableau& g, const Discrete& U, const Vec& tau) {
  const int N = static_cast<int>(tau.size()) - 1, s = g.s, d = U.dim();
  Discrete V;
  V.tau = tau;
  V.x.resize(d, N);
  V.K.resize(d, N * s);
  V.z = U.z;
  Vec y(d), dy(d);
  for (int j = 0; j < N; ++j) {
    U.eval(g, tau[j], y, dy);
    V.x.col(j) = y;
    for (int k = 0; k < s; ++k) {
      U.eval(g, tau[j] + g.c[k] * (tau[j + 1] - tau[j]), y, dy);
      V.K.col(j * s + k) = dy;
    }
  }
  return V;
}

Vec uniform_mesh(int N) {
  Vec tau(N + 1);
  for (int j = 0; j <= N; ++j) tau[j] = static_cast<double>(j) / N;
  return tau;
}

}  // namespace stsp::detail
