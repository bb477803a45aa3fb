// Floquet multipliers of a periodic orbit and the linearisation of an
// equilibrium.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/equilibria.hpp"
#include "stsp/error.hpp"
#include "stsp/orbit.hpp"
#include "orbit_internal.hpp"

namespace stsp {

std::string stability_name(Stability s) {
  switch (s) {
    case Stability::Stable: return "stable";
    case Stability::Unstable: return "unstable";
    case Stability::Marginal: return "marginal";
  }
  return "?";
}

namespace {

// Multiplier order: decreasing modulus; ties (conjugate pairs) by decreasing
// imaginary part, so the order does not depend on the eigen-solver's.
bool before(double mod_a, double im_a, double mod_b, double im_b) {
  if (mod_a != mod_b) return mod_a > mod_b;
  return im_a > im_b;
}

// Trivial multiplier, leading nontrivial one, verdict and kind, from the
// sorted multipliers already in r.
void classify(FloquetResult& r, double marginal_band) {
  const int n = static_cast<int>(r.multipliers.size());
  double best = INFINITY;
  for (int k = 0; k < n; ++k) {
    const double d = std::abs(r.multipliers[k] - 1.0);
    if (d < best) {
      best = d;
      r.trivial = k;
    }
  }
  r.trivial_distance = best;
  r.leading = -1;
  bool any_unstable = false, any_marginal = false;
  for (int k = 0; k < n; ++k) {
    if (k == r.trivial) continue;
    if (r.leading < 0) r.leading = k;
    if (r.modulus[k] > 1.0 + marginal_band) any_unstable = true;
    else if (r.modulus[k] >= 1.0 - marginal_band) any_marginal = true;
  }
  r.stability = any_unstable   ? Stability::Unstable
                : any_marginal ? Stability::Marginal
                               : Stability::Stable;
  r.leading_kind.clear();
  if (r.leading >= 0) {
    const auto mu = r.multipliers[r.leading];
    if (std::abs(mu.imag()) > 1e-12 * std::max(1.0, std::abs(mu)))
      r.leading_kind = "complex pair";
    else
      r.leading_kind = mu.real() >= 0 ? "real positive" : "real negative";
  }
}

}  // namespace

FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period, const Mat& M,
                               double marginal_band) {
  const int n = m.dim();
  if (M.rows() != n || M.cols() != n)
    throw InputError(fmt::format("monodromy must be {} x {}", n, n));
  if (!M.allFinite()) throw NumericalError("monodromy matrix is not finite");
  Eigen::EigenSolver<Mat> es(M, true);
  if (es.info() != Eigen::Success) throw NumericalError("eigenvalues of the monodromy failed");
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  const Eigen::VectorXcd ev = es.eigenvalues();
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return before(std::abs(ev[a]), ev[a].imag(), std::abs(ev[b]), ev[b].imag());
  });
  FloquetResult r;
  r.method = "monodromy eigenvalues";
  r.multipliers.resize(n);
  r.modulus.resize(n);
  r.argument.resize(n);
  r.exponents.resize(n);
  Vec f(n);
  m.rhs(0.0, x0, f);
  const double fnorm = f.norm();
  r.flow_invariance = fnorm > 0 ? (M * f - f).norm() / fnorm : INFINITY;
  Eigen::MatrixXcd vecs(n, n);
  for (int k = 0; k < n; ++k) {
    const int i = idx[k];
    r.multipliers[k] = ev[i];
    r.modulus[k] = std::abs(ev[i]);
    r.argument[k] = std::arg(ev[i]);
    r.exponents[k] = std::log(r.modulus[k]) / period;
    vecs.col(k) = es.eigenvectors().col(i);
  }
  // The trivial multiplier belongs to the eigenvector along the flow. It is
  // picked as the multiplier closest to 1; its alignment with f is reported
  // so that a wrong pick (another multiplier near 1) is visible.
  classify(r, marginal_band);
  if (fnorm > 0) {
    const Eigen::VectorXcd v = vecs.col(r.trivial);
    r.trivial_alignment = std::abs(v.dot(f.cast<std::complex<double>>())) / (v.norm() * fnorm);
  }
  r.monodromy_multipliers = r.multipliers;
  return r;
}

namespace {

struct QrStep {
  Mat Q, R;
};

QrStep qr_of(const Mat& A) {
  Eigen::HouseholderQR<Mat> qr(A);
  QrStep s;
  s.Q = qr.householderQ();
  s.R = qr.matrixQR().triangularView<Eigen::Upper>();
  return s;
}

}  // namespace

PeriodicEigenvalues periodic_eigenvalues(const std::vector<Mat>& factors, int max_passes) {
  if (factors.empty()) throw InputError("periodic eigenvalues need at least one factor");
  if (max_passes < 2) throw InputError(fmt::format("max passes = {} must be >= 2", max_passes));
  const Eigen::Index n = factors.front().rows();
  for (const auto& F : factors)
    if (F.rows() != n || F.cols() != n || !F.allFinite())
      throw NumericalError(fmt::format("monodromy factors must be finite {} x {} matrices", n, n));
  PeriodicEigenvalues pe;
  pe.factors = static_cast<int>(factors.size());

  // First pass over the raw factors; the spread of each R's diagonal says how
  // many neighbours can be multiplied together before their product loses
  // the weakest direction to round-off.
  constexpr double kMaxGroupSpread = 9.2;  // ln 1e4
  Mat Q = Mat::Identity(n, n);
  std::vector<Mat> groups;
  Mat G;
  double spread_sum = 0;
  for (const auto& F : factors) {
    QrStep st = qr_of(F * Q);
    const Vec d = st.R.diagonal().cwiseAbs();
    if (!(d.minCoeff() > 0))
      throw NumericalError("a monodromy factor is singular: no Floquet multipliers");
    const double spread = std::log(d.maxCoeff()) - std::log(d.minCoeff());
    if (G.size() > 0 && spread_sum + spread <= kMaxGroupSpread) {
      G = F * G;
      spread_sum += spread;
    } else {
      if (G.size() > 0) groups.push_back(G);
      G = F;
      spread_sum = spread;
    }
    Q = std::move(st.Q);
  }
  groups.push_back(G);
  pe.groups = static_cast<int>(groups.size());

  // Orthogonal iteration over the period until one pass changes the basis
  // only within blocks of at most 2 x 2.
  constexpr double kCoupled = 1e-10;
  std::vector<Mat> R(groups.size());
  Mat P;
  std::vector<int> block_end(static_cast<std::size_t>(n));  // last index of i's block
  for (pe.passes = 1; pe.passes <= max_passes; ++pe.passes) {
    Mat Qp = Q;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      QrStep st = qr_of(groups[g] * Qp);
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

  std::vector<double> logmod, arg;
  for (Eigen::Index b = 0; b < n;) {
    const Eigen::Index e = block_end[static_cast<std::size_t>(b)], s = e - b + 1;
    // Product of the factors' diagonal blocks (upper triangular), each
    // divided by its geometric-mean scale, the scales summed as logarithms.
    Mat T = Mat::Identity(s, s);
    double logscale = 0;
    for (const auto& Rg : R) {
      const Mat B = Rg.block(b, b, s, s);
      T = B * T;
      const double nt = T.cwiseAbs().maxCoeff();
      T /= nt;
      logscale += std::log(nt);
    }
    const Mat K = P.block(b, b, s, s) * T;
    Eigen::EigenSolver<Mat> es(K, false);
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
    return before(logmod[a], std::sin(arg[a]), logmod[b], std::sin(arg[b]));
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

FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period,
                               const std::vector<Mat>& factors, double marginal_band) {
  FloquetResult r = floquet_analysis(m, x0, period, monodromy_from_segments(factors), marginal_band);
  r.periodic = periodic_eigenvalues(factors);
  r.method = "periodic QR";
  const int n = m.dim();
  for (int k = 0; k < n; ++k) {
    r.multipliers[k] = r.periodic.values[k];
    r.modulus[k] = std::exp(r.periodic.log_modulus[k]);
    r.argument[k] = r.periodic.argument[k];
    r.exponents[k] = r.periodic.log_modulus[k] / period;
  }
  // trivial_alignment stays the monodromy eigenvector's, the one along f.
  classify(r, marginal_band);
  r.method_agreement = 0;
  for (int k = 0; k < n; ++k)
    if (r.modulus[k] >= 1e-6)
      r.method_agreement =
          std::max(r.method_agreement, std::abs(r.multipliers[k] - r.monodromy_multipliers[k]));
  return r;
}

EquilibriumResult refine_equilibrium(const Model& m, ConstVecRef guess, double tol, int max_it) {
  m.check_state(guess, "equilibrium guess");
  // The Newton iteration and the spectrum are the equilibria module's; this
  // adds the verdict in the orbit module's terms and the symmetry.
  NewtonOptions no;
  no.ftol = tol * (1.0 + guess.lpNorm<Eigen::Infinity>());
  no.max_iterations = max_it;
  const NewtonResult nr = newton_equilibrium(m, guess, no);
  EquilibriumResult r;
  r.x = nr.x;
  r.residual = nr.residual;
  r.iterations = nr.iterations;
  r.converged = nr.converged;
  if (!r.converged) {
    r.message = nr.reason.empty() ? "Newton did not converge" : nr.reason;
    return r;
  }
  r.message = "converged";
  Mat J(m.dim(), m.dim());
  m.jacobian(0.0, r.x, J);
  const Spectrum sp = analyse_spectrum(J);
  r.eigenvalues = sp.eigenvalues;
  r.stability = sp.stability == "stable"     ? Stability::Stable
                : sp.stability == "unstable" ? Stability::Unstable
                                             : Stability::Marginal;
  const auto perms = detail::unit_permutations(m);
  std::vector<SymmetryElement> kept;
  for (std::size_t k = 1; k < perms.size(); ++k) {
    const double d = ((detail::permuted(m, perms[k], r.x) - r.x).array().abs() /
                      (1.0 + r.x.array().abs())).maxCoeff();
    if (d <= 1e-8) kept.push_back({perms[k], 0, 1, d});
  }
  r.symmetry = m.units() > 0 && perms.size() > 1
                   ? detail::symmetry_summary(kept, m.units(), static_cast<int>(perms.size()) - 1,
                                              false)
                   : "n/a";
  return r;
}

}  // namespace stsp
