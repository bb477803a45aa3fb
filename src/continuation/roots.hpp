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

namespace stsp::detail {

// Brent's minimisation on [a, b] (golden sections with parabolic steps) of
// f, which returns nullopt where it cannot be evaluated (treated as +inf).
// Returns the abscissa of the minimum to within tol.
template <class F>
std::optional<double> brent_minimize(F&& f, double a, double b, double tol, int max_iterations = 100) {
  constexpr double kGold = 0.3819660112501051;  // (3 - sqrt(5)) / 2
  auto eval = [&](double x) {
    auto v = f(x);
    return v ? *v : INFINITY;
  };
  double x = a + kGold * (b - a), w = x, v = x;
  double fx = eval(x), fw = fx, fv = fx;
  if (!std::isfinite(fx)) return std::nullopt;
  double d = 0, e = 0;
  for (int it = 0; it < max_iterations; ++it) {
    const double m = 0.5 * (a + b);
    const double tol1 = tol + 1e-15 * std::abs(x), tol2 = 2 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) return x;
    bool golden = true;
    if (std::abs(e) > tol1) {
      // Parabola through (v, fv), (w, fw), (x, fx).
      double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      else q = -q;
      const double etemp = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * etemp) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = (x < m ? b : a) - x;
      d = kGold * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0 ? tol1 : -tol1);
    const double fu = eval(u);
    if (fu <= fx) {
      if (u < x) b = x;
      else a = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      if (u < x) a = u;
      else b = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  return x;
}

}  // namespace stsp::detail
