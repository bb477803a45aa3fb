#pragma once
// A finiteness check cheap enough for every right-hand side evaluation.
#include <cstddef>

namespace stsp::detail {

// v - v is 0 for a finite v and NaN for NaN and both infinities, and a NaN
// stays in any sum: two running sums in any order give the same answer, and
// the compiler may run them side by side. On the nine values of the
// network's right-hand side this costs a fraction of Eigen's allFinite() on
// a dynamic-size Ref, and it runs at every evaluation.
inline bool all_finite(const double* v, std::size_t n) {
  double even = 0.0, odd = 0.0;
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    even += v[i] - v[i];
    odd += v[i + 1] - v[i + 1];
  }
  if (i < n) even += v[i] - v[i];
  return even + odd == 0.0;
}

}  // namespace stsp::detail
