// Orthogonal iteration on a cyclic matrix product (a periodic QR).
#include "stsp/orbit/periodic_qr.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"

namespace stsp {

bool eigenvalue_before(double mod_a, double im_a, double mod_b, double im_b) {
  if (mod_a != mod_b) return mod_a > mod_b;
  return im_a > im_b;
}

namespace {

template <class M>
struct QrStep {
  M Q, R;
};

template <class M>
QrStep<M> qr_of(const M& A) {
  Eigen::HouseholderQR<M> qr(A);
  QrStep<M> s;
  s.Q = qr.householderQ();
  s.R = qr.matrixQR().template triangularView<Eigen::Upper>();
  return s;
}

// M is Mat, or a fixed-size matrix for the three-neuron network's 9 x 9
// factors: its products and QRs then allocate nothing, and cost a third.
template <class M>
PeriodicEigenvalues periodic_eigenvalues_of(const std::vector<M>& factors, int max_passes) {
  const Eigen::Index n = factors.front().rows();
  PeriodicEigenvalues pe;
  pe.factors = static_cast<int>(factors.size());

  // First pass over the raw factors; the spread of each R's diagonal says how
  // many neighbours can be multiplied together before their product loses
  // the weakest direction to round-off.
  constexpr double kMaxGroupSpread = 9.2;  // ln 1e4
  M Q = M::Identity(n, n);
  std::vector<M> groups;
  M G;
  bool have_group = false;
  double spread_sum = 0;
  for (const auto& F : factors) {
    QrStep<M> st = qr_of<M>(F * Q);
    const Vec d = st.R.diagonal().cwiseAbs();
    if (!(d.minCoeff() > 0))
      throw NumericalError("a monodromy factor is singular: no Floquet multipliers");
    const double spread = std::log(d.maxCoeff()) - std::log(d.minCoeff());
    if (have_group && spread_sum + spread <= kMaxGroupSpread) {
      G = F * G;
      spread_sum += spread;
    } else {
      if (have_group) groups.push_back(G);
      G = F;
      have_group = true;
      spread_sum = spread;
    }
    Q = std::move(st.Q);
  }
  groups.push_back(G);
  pe.groups = static_cast<int>(groups.size());

  // Orthogonal iteration over the period until one pass changes the basis
  // only within blocks of at most 2 x 2.
  constexpr double kCoupled = 1e-10;
  std::vector<M> R(groups.size());
  M P;
  std::vector<int> block_end(static_cast<std::size_t>(n));  // last index of i's block
  for (pe.passes = 1; pe.passes <= max_passes; ++pe.passes) {
    M Qp = Q;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      QrStep<M> st = qr_of<M>(groups[g] * Qp);
      Qp = std::move(st.Q);
      R[g] = std::move(st.R);
    }
    P = Q.transpose() * Qp;
    // Blocks: intervals joined by every significant entry below the diagonal.
    for (Eigen::Index i = 0; i < n; ++i) block_end[static_cast<std::size_t>(i)] = static_cast<int>(i);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = j + 1; i < n; ++i)
        if (std::abs(P(i, j)) > kCoupled)
          block_end[static_cast<std::size_t>(j)] =
              std::max(block_end[static_cast<std::size_t>(j)], static_cast<int>(i));
    pe.max_block = 0;
    for (Eigen::Index i = 0; i < n;) {
      int e = block_end[static_cast<std::size_t>(i)];
      for (int k = static_cast<int>(i); k <= e; ++k) e = std::max(e, block_end[static_cast<std::size_t>(k)]);
      for (int k = static_cast<int>(i); k <= e; ++k) block_end[static_cast<std::size_t>(k)] = e;
      pe.max_block = std::max(pe.max_block, e - static_cast<int>(i) + 1);
      i = e + 1;
    }
    pe.converged = pe.max_block <= 2;
    // One pass from a start is not enough to trust a split into blocks.
    if ((pe.converged && pe.passes >= 2) || pe.passes == max_passes) break;
    Q = std::move(Qp);
  }
  pe.passes = std::min(pe.passes, max_passes);

  pe.residual = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (i > block_end[static_cast<std::size_t>(j)]) pe.residual = std::max(pe.residual, std::abs(P(i, j)));

  // A diagonal block: on the stack for a fixed-size M.
  using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, M::MaxRowsAtCompileTime,
                              M::MaxColsAtCompileTime>;
  std::vector<double> logmod, arg;
  for (Eigen::Index b = 0; b < n;) {
    const Eigen::Index e = block_end[static_cast<std::size_t>(b)], s = e - b + 1;
    // Product of the factors' diagonal blocks (upper triangular), each
    // divided by its geometric-mean scale, the scales summed as logarithms.
    Block T = Block::Identity(s, s);
    double logscale = 0;
    for (const auto& Rg : R) {
      const Block B = Rg.block(b, b, s, s);
      T = B * T;
      const double nt = T.cwiseAbs().maxCoeff();
      T /= nt;
      logscale += std::log(nt);
    }
    const Block K = P.block(b, b, s, s) * T;
    Eigen::EigenSolver<Block> es(K, false);
    if (es.info() != Eigen::Success) throw NumericalError("eigenvalues of a periodic block failed");
    for (Eigen::Index k = 0; k < s; ++k) {
      const std::complex<double> lam = es.eigenvalues()[k];
      logmod.push_back(std::log(std::abs(lam)) + logscale);
      arg.push_back(std::arg(lam));
    }
    b = e + 1;
  }
  std::vector<int> idx(static_cast<std::size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return eigenvalue_before(logmod[a], std::sin(arg[a]), logmod[b], std::sin(arg[b]));
  });
  pe.values.resize(n);
  pe.log_modulus.resize(n);
  pe.argument.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int i = idx[static_cast<std::size_t>(k)];
    pe.log_modulus[k] = logmod[i];
    pe.argument[k] = arg[i];
    pe.values[k] = std::polar(std::exp(logmod[i]), arg[i]);
  }
  return pe;
}

}  // namespace

PeriodicEigenvalues periodic_eigenvalues(const std::vector<Mat>& factors, int max_passes) {
  if (factors.empty()) throw InputError("periodic eigenvalues need at least one factor");
  if (max_passes < 2) throw InputError(fmt::format("max passes = {} must be >= 2", max_passes));
  const Eigen::Index n = factors.front().rows();
  for (const auto& F : factors)
    if (F.rows() != n || F.cols() != n || !F.allFinite())
      throw NumericalError(fmt::format("monodromy factors must be finite {} x {} matrices", n, n));
  if (n == 9) {
    using M9 = Eigen::Matrix<double, 9, 9>;
    return periodic_eigenvalues_of(std::vector<M9>(factors.begin(), factors.end()), max_passes);
  }
  return periodic_eigenvalues_of(factors, max_passes);
}

}  // namespace stsp
