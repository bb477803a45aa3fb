#pragma once
// Every equilibrium Newton finds from a seeded set of starts, deduplicated
// both as states and up to the model's permutation symmetry.
#include <cstdint>
#include <string>
#include <vector>

#include "stsp/equilibria/equilibrium.hpp"

namespace stsp {

// An equilibrium of the search and where it came from.
struct FoundEquilibrium : Equilibrium {
  int seed_index = -1;     // first seed that converged to it (-1: a permuted copy)
  int hits = 0;            // seeds that converged to it
  int symmetry_class = 0;  // equilibria with equal class are permutations of each other
};

struct EquilibriaOptions {
  NewtonOptions newton;
  double dedup_tol = 1e-7;  // relative, for "same equilibrium"; symmetry at its square root
  // Add every permuted copy of each equilibrium found (a model whose units()
  // are interchangeable maps equilibria to equilibria under their
  // permutations): a class is then complete whichever of its copies a seed
  // reached. Each copy is refined by Newton, so a model whose units are not
  // interchangeable gains nothing false. Copies have hits = 0, seed_index -1.
  bool every_copy = true;
  void validate() const;
};

struct EquilibriaResult {
  std::vector<FoundEquilibrium> equilibria;  // sorted by class, then state
  int seeds = 0, converged = 0, classes = 0;
  std::vector<std::string> failures;         // one reason per failed seed (deduplicated)
};

// Seeds: for the STSP network, states with u and φ at their equilibrium
// values given x (so only x is guessed), covering symmetric (all x equal),
// one-winner / one-loser and fully asymmetric patterns over the range the
// potentials can reach; for other models, the default start, the origin and
// pseudo-random points. Deterministic in `seed`.
std::vector<Vec> equilibrium_seeds(const Model& m, int count, std::uint64_t seed);

EquilibriaResult find_equilibria(const Model& m, const std::vector<Vec>& seeds,
                                 const EquilibriaOptions& opts = {});

// The equilibrium of `result` with the fewest unstable eigenvalues (ties:
// the first in the result's order); nullptr when the search found none.
const FoundEquilibrium* least_unstable(const EquilibriaResult& result);

}  // namespace stsp
