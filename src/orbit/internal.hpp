#pragma once
// Helpers shared by the orbit sources; not part of the public API.
#include <string>
#include <vector>

#include "stsp/orbit/character.hpp"
#include "stsp/orbit/floquet.hpp"

namespace stsp::detail {

// Every permutation of the model's units (identity first); only the identity
// when the model has no units or too many (> 6) to enumerate.
std::vector<std::vector<int>> unit_permutations(const Model& m);
// The state with unit i's variables taken from unit perm[i].
Vec permuted(const Model& m, const std::vector<int>& perm, const Vec& x);
// One line for a set of surviving symmetry elements: "synchronous SN" when
// all `nonidentity` permutations survive without a time shift, "rotating
// wave ZN" (plus extra elements), the element labels, or "none".
// Trivial multiplier (the one closest to 1), leading nontrivial one, verdict
// and kind, from the sorted multipliers already in r.
void classify_multipliers(FloquetResult& r, double marginal_band);
std::string symmetry_summary(const std::vector<SymmetryElement>& elements, int units,
                             int nonidentity, bool rotating_wave);

}  // namespace stsp::detail
