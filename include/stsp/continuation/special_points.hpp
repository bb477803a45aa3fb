#pragma once
// The k-th special point (from 1) of a branch among those of some types:
// how `--switch K`, `--from-hopf K` and the Python module's `switch=` pick
// the point they start from.
#include <initializer_list>
#include <string>
#include <vector>

#include "stsp/core/error.hpp"

namespace stsp {

// Throws NumericalError when the branch has fewer than k of them.
template <class Point>
const Point& nth_special(const std::vector<Point>& special, int k,
                         std::initializer_list<const char*> types, const std::string& what) {
  int seen = 0;
  for (const auto& s : special)
    for (const char* t : types)
      if (s.type == t && ++seen == k) return s;
  // Without fmt: an installed header includes only what the package's users get.
  throw NumericalError(what + " " + std::to_string(k) + " is not on the branch (it has " +
                       std::to_string(seen) + ")");
}

}  // namespace stsp
