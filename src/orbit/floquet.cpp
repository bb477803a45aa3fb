// Floquet multipliers of a periodic orbit.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/orbit/floquet.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "internal.hpp"

namespace stsp {

namespace detail {

void classify_multipliers(FloquetResult& r, double marginal_band) {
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

}  // namespace detail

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
    return eigenvalue_before(std::abs(ev[a]), ev[a].imag(), std::abs(ev[b]), ev[b].imag());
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
  detail::classify_multipliers(r, marginal_band);
  if (fnorm > 0) {
    const Eigen::VectorXcd v = vecs.col(r.trivial);
    r.trivial_alignment = std::abs(v.dot(f.cast<std::complex<double>>())) / (v.norm() * fnorm);
  }
  r.monodromy_multipliers = r.multipliers;
  return r;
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
  detail::classify_multipliers(r, marginal_band);
  r.method_agreement = 0;
  for (int k = 0; k < n; ++k)
    if (r.modulus[k] >= 1e-6)
      r.method_agreement =
          std::max(r.method_agreement, std::abs(r.multipliers[k] - r.monodromy_multipliers[k]));
  return r;
}

FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period,
                               const std::vector<Mat>& reduced_factors, int k,
                               double marginal_band) {
  if (k < 1) throw InputError(fmt::format("symmetry order {} must be >= 1", k));
  if (k == 1) return floquet_analysis(m, x0, period, reduced_factors, marginal_band);
  // R's eigen-decomposition, raised to the power k: the same eigenvectors
  // (the trivial one along f), multipliers mu = lambda^k.
  FloquetResult r = floquet_analysis(m, x0, period, monodromy_from_segments(reduced_factors),
                                     marginal_band);
  const PeriodicEigenvalues pe = periodic_eigenvalues(reduced_factors);
  const int n = m.dim();
  std::vector<double> logmod(static_cast<std::size_t>(n)), arg(static_cast<std::size_t>(n));
  Eigen::VectorXcd mono(n);
  for (int i = 0; i < n; ++i) {
    logmod[static_cast<std::size_t>(i)] = k * pe.log_modulus[i];
    arg[static_cast<std::size_t>(i)] = std::arg(std::polar(1.0, k * pe.argument[i]));
    mono[i] = std::pow(r.monodromy_multipliers[i], k);
  }
  std::vector<int> idx(static_cast<std::size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return eigenvalue_before(logmod[static_cast<std::size_t>(a)], std::sin(arg[static_cast<std::size_t>(a)]),
                             logmod[static_cast<std::size_t>(b)], std::sin(arg[static_cast<std::size_t>(b)]));
  });
  std::vector<int> midx(static_cast<std::size_t>(n));
  std::iota(midx.begin(), midx.end(), 0);
  std::stable_sort(midx.begin(), midx.end(), [&](int a, int b) {
    return eigenvalue_before(std::abs(mono[a]), mono[a].imag(), std::abs(mono[b]), mono[b].imag());
  });
  r.periodic = pe;
  r.method = "periodic QR";
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(idx[static_cast<std::size_t>(j)]);
    r.modulus[j] = std::exp(logmod[i]);
    r.argument[j] = arg[i];
    r.multipliers[j] = std::polar(r.modulus[j], arg[i]);
    r.exponents[j] = logmod[i] / period;
    r.monodromy_multipliers[j] = mono[midx[static_cast<std::size_t>(j)]];
  }
  // trivial_alignment and flow_invariance stay R's (R f = f as M f = f).
  detail::classify_multipliers(r, marginal_band);
  r.method_agreement = 0;
  for (int j = 0; j < n; ++j)
    if (r.modulus[j] >= 1e-6)
      r.method_agreement =
          std::max(r.method_agreement, std::abs(r.multipliers[j] - r.monodromy_multipliers[j]));
  return r;
}

}  // namespace stsp
