// The equilibrium search: seeds, Newton from each, deduplication and
// symmetry classes.
#include "stsp/equilibria/search.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "../orbit/internal.hpp"
#include "stsp/model/stsp_network.hpp"

namespace stsp {

void EquilibriaOptions::validate() const {
  newton.validate();
  if (!(dedup_tol > 0) || !std::isfinite(dedup_tol))
    throw InputError(fmt::format("dedup tolerance = {} must be a positive number", dedup_tol));
}

std::vector<Vec> equilibrium_seeds(const Model& m, int count, std::uint64_t seed) {
  if (count < 1) throw InputError(fmt::format("seed count {} must be >= 1", count));
  std::vector<Vec> seeds;
  Random rng(seed);
  const auto* net = dynamic_cast<const IsolatedNetwork*>(&m);
  if (!net) {
    seeds.push_back(m.default_initial_state());
    seeds.push_back(Vec::Zero(m.dim()));
    // Without a natural scale, draws cycle through three decades around the
    // size of the default start.
    const double scale = 1.0 + m.default_initial_state().lpNorm<Eigen::Infinity>();
    for (int k = 0; static_cast<int>(seeds.size()) < count; ++k) {
      const double s = scale * std::pow(10.0, k % 3);
      Vec x(m.dim());
      for (auto& v : x) v = s * rng.normal();
      seeds.push_back(x);
    }
    seeds.resize(static_cast<std::size_t>(count));
    return seeds;
  }
  const StspParameters& p = net->params();
  const int n = p.n;
  // At an equilibrium u and φ follow from x, and |x| is bounded by the
  // largest excitation (w0 / Γ) and inhibition (z0 (N-1) U_max / Γ).
  const double hi = p.w0 / p.gamma + 1.0;
  const double lo = -p.z0 * (n - 1) * p.umax / p.gamma - 1.0;
  auto state_from_x = [&](const std::vector<double>& xs) {
    Vec s(3 * n);
    for (int i = 0; i < n; ++i) {
      const double y = firing_rate(p.a, xs[static_cast<std::size_t>(i)]);
      s[i] = xs[static_cast<std::size_t>(i)];
      s[n + i] = 1.0 + (p.umax - 1.0) * y;
      s[2 * n + i] = 1.0 - s[n + i] * y / p.umax;
    }
    return s;
  };
  // A structured part (about half the budget) guarantees the symmetric and
  // one-different patterns are tried whatever the count; random draws fill up.
  const int k = std::max(2, static_cast<int>(std::sqrt(count / 2.0)));
  auto level = [&](int i) { return lo + (hi - lo) * i / (k - 1); };
  for (int i = 0; i < k && static_cast<int>(seeds.size()) < count; ++i)
    seeds.push_back(state_from_x(std::vector<double>(static_cast<std::size_t>(n), level(i))));
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k && static_cast<int>(seeds.size()) < count; ++j) {
      if (i == j) continue;
      std::vector<double> xs(static_cast<std::size_t>(n), level(j));
      xs[0] = level(i);
      seeds.push_back(state_from_x(xs));
    }
  while (static_cast<int>(seeds.size()) < count) {
    std::vector<double> xs(static_cast<std::size_t>(n));
    for (auto& v : xs) v = rng.uniform(lo, hi);
    seeds.push_back(state_from_x(xs));
  }
  return seeds;
}

EquilibriaResult find_equilibria(const Model& m, const std::vector<Vec>& seeds,
                                 const EquilibriaOptions& o) {
  o.validate();
  EquilibriaResult res;
  res.seeds = static_cast<int>(seeds.size());
  std::map<std::string, int> failure_counts;
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    m.check_state(seeds[s], fmt::format("seed {}", s));
    const NewtonResult nr = newton_equilibrium(m, seeds[s], o.newton);
    if (!nr.converged) {
      // Group reasons by their leading words so the list stays short.
      const std::string key = nr.reason.substr(0, nr.reason.find(" ("));
      ++failure_counts[key.substr(0, key.find(" at |f|"))];
      continue;
    }
    ++res.converged;
    auto it = std::find_if(res.equilibria.begin(), res.equilibria.end(),
                           [&](const FoundEquilibrium& e) { return same_state(e.x, nr.x, o.dedup_tol); });
    if (it != res.equilibria.end()) {
      ++it->hits;
      continue;
    }
    FoundEquilibrium e;
    static_cast<Equilibrium&>(e) = equilibrium_from(m, nr, std::sqrt(o.dedup_tol));
    e.seed_index = static_cast<int>(s);
    e.hits = 1;
    res.equilibria.push_back(std::move(e));
  }
  for (const auto& [reason, c] : failure_counts)
    res.failures.push_back(fmt::format("{} seeds: {}", c, reason));
  if (o.every_copy && m.units() > 1) {
    const std::size_t found = res.equilibria.size();
    const auto perms = detail::unit_permutations(m);
    for (std::size_t i = 0; i < found; ++i)
      for (const auto& p : perms) {
        const Vec y = detail::permuted(m, p, res.equilibria[i].x);
        const auto known = [&](const FoundEquilibrium& e) { return same_state(e.x, y, o.dedup_tol); };
        if (std::any_of(res.equilibria.begin(), res.equilibria.end(), known)) continue;
        const NewtonResult nr = newton_equilibrium(m, y, o.newton);
        if (!nr.converged || !same_state(nr.x, y, std::sqrt(o.dedup_tol))) continue;
        FoundEquilibrium e;
        static_cast<Equilibrium&>(e) = equilibrium_from(m, nr, std::sqrt(o.dedup_tol));
        res.equilibria.push_back(std::move(e));
      }
  }

  // Classes: equal canonical forms. Ordered by the canonical state so the
  // output does not depend on which seed happened to find a class first.
  std::vector<Vec> canon;
  for (const auto& e : res.equilibria) canon.push_back(canonical_permutation(m, e.x));
  std::vector<std::size_t> order(res.equilibria.size());
  std::iota(order.begin(), order.end(), 0);
  auto lex_less = [&](std::size_t a, std::size_t b) {
    const Vec& ca = canon[a];
    const Vec& cb = canon[b];
    for (Eigen::Index k = 0; k < ca.size(); ++k)
      if (std::abs(ca[k] - cb[k]) > o.dedup_tol * (1.0 + std::abs(ca[k])))
        return ca[k] < cb[k];
    // Same class: order the copies by their own states.
    const Vec& xa = res.equilibria[a].x;
    const Vec& xb = res.equilibria[b].x;
    for (Eigen::Index k = 0; k < xa.size(); ++k)
      if (xa[k] != xb[k]) return xa[k] < xb[k];
    return false;
  };
  std::sort(order.begin(), order.end(), lex_less);
  std::vector<FoundEquilibrium> sorted;
  std::vector<Vec> sorted_canon;
  for (std::size_t i : order) {
    sorted.push_back(std::move(res.equilibria[i]));
    sorted_canon.push_back(canon[i]);
  }
  int cls = -1;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i == 0 || !same_state(sorted_canon[i - 1], sorted_canon[i], o.dedup_tol)) ++cls;
    sorted[i].symmetry_class = cls;
  }
  res.classes = cls + 1;
  res.equilibria = std::move(sorted);
  return res;
}

const FoundEquilibrium* least_unstable(const EquilibriaResult& result) {
  if (result.equilibria.empty()) return nullptr;
  const FoundEquilibrium* best = &result.equilibria.front();
  for (const auto& e : result.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  return best;
}

}  // namespace stsp
