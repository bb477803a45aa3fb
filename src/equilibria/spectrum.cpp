// The spectrum of a Jacobian and its verdict.
#include "stsp/equilibria/spectrum.hpp"

#include <algorithm>
#include <complex>
#include <vector>

#include "stsp/core/error.hpp"

namespace stsp {

Spectrum analyse_spectrum(const Mat& J, double rel_tol) {
  Spectrum s;
  Eigen::EigenSolver<Mat> es(J, false);
  if (es.info() != Eigen::Success) throw NumericalError("eigenvalue iteration did not converge");
  s.eigenvalues = es.eigenvalues();
  std::vector<std::complex<double>> v(s.eigenvalues.data(),
                                      s.eigenvalues.data() + s.eigenvalues.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  for (std::size_t i = 0; i < v.size(); ++i) s.eigenvalues[static_cast<Eigen::Index>(i)] = v[i];
  double radius = 0;
  for (auto z : v) radius = std::max(radius, std::abs(z));
  const double tol = rel_tol * std::max(1.0, radius);
  bool marginal = false;
  for (auto z : v) {
    if (z.real() > tol) {
      ++s.unstable;
      if (std::abs(z.imag()) > tol) ++s.unstable_complex;
    } else if (z.real() >= -tol) {
      marginal = true;
    }
  }
  s.stability = s.unstable > 0 ? Stability::Unstable
                : marginal     ? Stability::Marginal
                               : Stability::Stable;
  return s;
}

}  // namespace stsp
