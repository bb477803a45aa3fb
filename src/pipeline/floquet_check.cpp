#include "stsp/pipeline/floquet_check.hpp"

#include <fmt/format.h>

#include "stsp/orbit/attractor.hpp"

namespace stsp {

FloquetCheck floquet_check(const Model& m, ConstVecRef start) {
  FloquetCheck c;
  const AttractorResult a = find_attractor(m, start, OrbitOptions{});
  if (a.kind != AttractorKind::Cycle) {
    c.status = fmt::format("{}: {}", attractor_kind_name(a.kind), a.message);
    return c;
  }
  c.period = a.orbit.period;
  c.exponents.assign(a.floquet.exponents.data(),
                     a.floquet.exponents.data() + a.floquet.exponents.size());
  c.status = "cycle";
  return c;
}

}  // namespace stsp
