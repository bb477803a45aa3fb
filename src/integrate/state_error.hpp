#pragma once
// Private to the library: the error norm of the explicit Runge-Kutta
// integrations that carry derivatives along with the state (the variational
// flow's carrier, the cycle curves' second variations).
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace stsp::detail {

// odeint's default error norm, max_i |err_i| / (atol + rtol (|z_i| + |h| |z_i'|)),
// over the state (the first n components of z) and, unless `derivatives`
// is 0, over the rest of z with its terms divided by `derivative_factor`.
// Without them the derivatives ride along on the state's steps, as CVODES
// does with sensitivity error control off. With `columns`, |z_i| of a
// derivative entry is the largest |z_j| of its column of n entries (the
// entries after the last whole column, the divergence, keep their own).
class StateErrorChecker {
 public:
  using value_type = double;
  // Odeint's controlled stepper names error_checker_type() as a default
  // argument, which clang instantiates; every use passes the tolerances.
  StateErrorChecker() : StateErrorChecker(1e-6, 1e-6, 0, 0, 1.0, false) {}
  StateErrorChecker(double eps_abs, double eps_rel, std::size_t n, std::size_t derivatives,
                    double derivative_factor, bool columns)
      : abs_(eps_abs), rel_(eps_rel), n_(n), end_(n + derivatives),
        inv_factor_(1.0 / derivative_factor), columns_(columns && n > 0) {}
  template <class Algebra, class StateT, class Deriv, class Err, class Time>
  double error(Algebra&, const StateT& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    const double adt = std::abs(dt);
    double e = 0;
    if (columns_) {
      auto term = [&](std::size_t i, double size) {
        return std::abs(x_err[i]) / (abs_ + rel_ * (size + adt * std::abs(dxdt_old[i])));
      };
      for (std::size_t i = 0; i < n_; ++i) e = std::max(e, term(i, std::abs(x_old[i])));
      double d = 0;  // the derivatives' terms, before the factor
      std::size_t i = n_;
      for (; i + n_ <= end_; i += n_) {
        double size = 0;
        for (std::size_t r = 0; r < n_; ++r) size = std::max(size, std::abs(x_old[i + r]));
        for (std::size_t r = 0; r < n_; ++r) d = std::max(d, term(i + r, size));
      }
      for (; i < end_; ++i) d = std::max(d, term(i, std::abs(x_old[i])));
      return std::max(e, d * inv_factor_);
    }
    if (end_ < kChunk) {  // small systems: the plain loop is quicker
      auto term = [&](std::size_t i) {
        return std::abs(x_err[i]) /
               (abs_ + rel_ * (std::abs(x_old[i]) + adt * std::abs(dxdt_old[i])));
      };
      for (std::size_t i = 0; i < n_; ++i) e = std::max(e, term(i));
      for (std::size_t i = n_; i < end_; ++i) e = std::max(e, term(i) * inv_factor_);
      return e;
    }
    // The terms go through a buffer first: the divisions then vectorise,
    // which a loop with the max reduction in it does not (it would need
    // -ffast-math). With 91 components they are most of a step's cost.
    double buf[kChunk];
    auto scan = [&](std::size_t from, std::size_t to, double factor) {
      for (std::size_t i0 = from; i0 < to; i0 += kChunk) {
        const std::size_t m = std::min(kChunk, to - i0);
        for (std::size_t j = 0; j < m; ++j) {
          const std::size_t i = i0 + j;
          buf[j] = std::abs(x_err[i]) /
                   (abs_ + rel_ * (std::abs(x_old[i]) + adt * std::abs(dxdt_old[i])));
        }
        if (factor != 1.0)
          for (std::size_t j = 0; j < m; ++j) buf[j] *= factor;
        for (std::size_t j = 0; j < m; ++j) e = std::max(e, buf[j]);
      }
    };
    scan(0, n_, 1.0);
    scan(n_, end_, inv_factor_);
    return e;
  }

 private:
  static constexpr std::size_t kChunk = 32;
  double abs_, rel_;
  std::size_t n_, end_;
  double inv_factor_;
  bool columns_;
};

}  // namespace stsp::detail
