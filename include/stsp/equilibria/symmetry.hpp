#pragma once
// Permutation symmetry of a state of a model with identical units
// (units() > 0): unit i holds the variables v * units() + i.
#include <cstdint>
#include <string>

#include "stsp/model/model.hpp"

namespace stsp {

struct SymmetryInfo {
  // Sizes of the groups of equal units, e.g. "3", "2+1", "1+1+1" ("" without
  // units): units i and j are equal when their variables differ by at most
  // tol * (1 + |x|_inf).
  std::string pattern;
  std::int64_t copies = 1;  // distinct permuted copies: N! / prod(group size!); -1: > 2^63 - 1
  // The permutations that map x to itself, each component within tol
  // relative to 1 + |x_i|: "(2 3)", "synchronous S3", "none"; "n/a" without
  // units (or with too many to enumerate).
  std::string fixed_by;
};
SymmetryInfo symmetry_of(const Model& m, ConstVecRef x, double tol);

// The state with its units sorted into a canonical order (identity if units() == 0).
Vec canonical_permutation(const Model& m, ConstVecRef x);
// States equal within tol * (1 + max|a|) in the max-norm.
bool same_state(ConstVecRef a, ConstVecRef b, double tol);

}  // namespace stsp
