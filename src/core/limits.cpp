#include "stsp/core/limits.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp::limits {

void check_limit(double count, double limit, const std::string& what, const std::string& unit,
                 const std::string& hint) {
  if (std::isfinite(count) && count <= limit) return;
  throw InputError(fmt::format("{} gives {:.4g} {}; the limit is {:.4g} ({})", what, count, unit,
                               limit, hint));
}

}  // namespace stsp::limits
