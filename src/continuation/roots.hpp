#pragma once
// Scalar root finding for the test functions of special points.
#include <cmath>
#include <optional>
#include <utility>

namespace stsp::detail {

// The Illinois variant of regula falsi on [a, b] with f(a) fa and f(b) fb of
// opposite signs: superlinear like the secant method, but the root stays
// bracketed. f returns nullopt where it cannot be evaluated (the bracket is
// then bisected). Returns the last iterate once the bracket is narrower than
// xtol or |f| <= ftol.
template <class F>
std::optional<double> illinois(F&& f, double a, double fa, double b, double fb, double xtol,
                               double ftol, int max_iterations = 80) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  if ((fa > 0) == (fb > 0)) return std::nullopt;
  for (int it = 0; it < max_iterations; ++it) {
    double c = b - fb * (b - a) / (fb - fa);
    const double lo = std::min(a, b), hi = std::max(a, b);
    if (!(c > lo && c < hi)) c = 0.5 * (a + b);
    auto fc = f(c);
    if (!fc) {
      c = 0.5 * (a + b);
      fc = f(c);
      if (!fc) return std::nullopt;
    }
    if (*fc == 0 || std::abs(*fc) <= ftol) return c;
    if ((*fc > 0) != (fb > 0)) {
      a = b;
      fa = fb;
    } else {
      fa *= 0.5;
    }
    b = c;
    fb = *fc;
    if (std::abs(b - a) <= xtol) return b;
  }
  return b;
}

}  // namespace stsp::detail
