// Permutation symmetry of states: groups of equal units, copies, the
// permutations that fix a state, and a canonical order.
#include "stsp/equilibria/symmetry.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numeric>
#include <vector>

#include "../orbit/internal.hpp"

namespace stsp {

bool same_state(ConstVecRef a, ConstVecRef b, double tol) {
  return (a - b).lpNorm<Eigen::Infinity>() <= tol * (1.0 + a.lpNorm<Eigen::Infinity>());
}

namespace {

// Variables of unit i, in the model's layout.
Vec unit_vars(ConstVecRef x, int units, int i) {
  const int per = static_cast<int>(x.size()) / units;
  Vec v(per);
  for (int k = 0; k < per; ++k) v[k] = x[k * units + i];
  return v;
}

// N! / prod(k!) as a product of binomials, each built up exactly
// (C(m, j) = C(m, j-1) (m - j + 1) / j divides without remainder); -1 once it
// passes int64 (from about 21 units on): the quotient of two overflowed
// factorials was garbage and, wrapped to zero, a division by zero.
std::int64_t multinomial(const std::vector<int>& sizes) {
  std::int64_t total = 1;
  int m = 0;
  for (int k : sizes) {
    std::int64_t binomial = 1;
    for (int j = 1; j <= k; ++j) {
      const int top = m + j;
      const std::int64_t q = binomial / j, r = binomial % j;
      // binomial * top / j without overflowing the intermediate product.
      std::int64_t a = 0, b = 0;
      if (__builtin_mul_overflow(q, top, &a) || __builtin_mul_overflow(r, top, &b)) return -1;
      binomial = a + b / j;
    }
    m += k;
    if (__builtin_mul_overflow(total, binomial, &total)) return -1;
  }
  return total;
}

}  // namespace

Vec canonical_permutation(const Model& m, ConstVecRef x) {
  const int units = m.units();
  if (units <= 0) return x;
  std::vector<int> order(static_cast<std::size_t>(units));
  std::iota(order.begin(), order.end(), 0);
  const int per = m.dim() / units;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (int k = 0; k < per; ++k) {
      const double va = x[k * units + a], vb = x[k * units + b];
      if (va != vb) return va < vb;
    }
    return false;
  });
  Vec y(x.size());
  for (int k = 0; k < per; ++k)
    for (int i = 0; i < units; ++i) y[k * units + i] = x[k * units + order[static_cast<std::size_t>(i)]];
  return y;
}

SymmetryInfo symmetry_of(const Model& m, ConstVecRef x, double tol) {
  SymmetryInfo s;
  const int units = m.units();
  if (units <= 0) {
    s.pattern = "";
    s.fixed_by = "n/a";
    return s;
  }
  std::vector<int> group(static_cast<std::size_t>(units), -1);
  std::vector<int> sizes;
  const double scale = tol * (1.0 + x.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < units; ++i) {
    if (group[static_cast<std::size_t>(i)] >= 0) continue;
    group[static_cast<std::size_t>(i)] = static_cast<int>(sizes.size());
    int size = 1;
    const Vec vi = unit_vars(x, units, i);
    for (int j = i + 1; j < units; ++j)
      if (group[static_cast<std::size_t>(j)] < 0 &&
          (vi - unit_vars(x, units, j)).lpNorm<Eigen::Infinity>() <= scale) {
        group[static_cast<std::size_t>(j)] = group[static_cast<std::size_t>(i)];
        ++size;
      }
    sizes.push_back(size);
  }
  std::sort(sizes.rbegin(), sizes.rend());
  s.copies = multinomial(sizes);
  s.pattern = fmt::format("{}", fmt::join(sizes, "+"));

  const Vec xs = x;
  const auto perms = detail::unit_permutations(m);
  std::vector<SymmetryElement> kept;
  for (std::size_t k = 1; k < perms.size(); ++k) {
    const double d = ((detail::permuted(m, perms[k], xs) - xs).array().abs() /
                      (1.0 + xs.array().abs())).maxCoeff();
    if (d <= tol) kept.push_back({perms[k], 0, 1, d});
  }
  s.fixed_by = perms.size() > 1 ? detail::symmetry_summary(kept, units,
                                                           static_cast<int>(perms.size()) - 1, false)
                                : "n/a";
  return s;
}

}  // namespace stsp
