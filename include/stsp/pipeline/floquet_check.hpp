#pragma once
// The cross-check of a Lyapunov spectrum on a periodic orbit: the cycle that
// `stsp orbit` finds from the same start (transient + shooting) and its
// Floquet exponents ln|mu|/T, from the periodic QR of its monodromy factors.
#include <cmath>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"

namespace stsp {

struct FloquetCheck {
  std::string status;  // "cycle", or why there is no cycle to compare with
  double period = NAN;             // [s]; NaN without a cycle
  std::vector<double> exponents;   // ln|mu|/T, as the orbit code orders them; empty without
};

// The attractor reached from `start` with the orbit code's defaults; a
// cycle's period and Floquet exponents, else the attractor's kind and message.
FloquetCheck floquet_check(const Model& m, ConstVecRef start);

}  // namespace stsp
