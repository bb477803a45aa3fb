#pragma once
// The one verdict on an equilibrium or a periodic orbit, from its spectrum.
#include <string>

namespace stsp {

enum class Stability { Stable, Unstable, Marginal };
std::string stability_name(Stability s);  // "stable", "unstable", "marginal"

}  // namespace stsp
