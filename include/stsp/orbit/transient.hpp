#pragma once
// A transient run that detects where a trajectory settles: an oscillation
// found by returns to a Poincaré section (its first guess for shooting), an
// equilibrium, or neither.
#include <string>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct TransientOptions {
  IntegratorOptions integrator = default_integrator();
  double settle = 5.0;              // run before the section is chosen [model time]
  // The settling run and the window that chooses the section go at
  // max(this, integrator.rtol), atol 1e-2 of it; the returns at
  // `integrator`'s tolerances. The attractor's pull before the first return
  // takes the loose run's errors away: C1's transient takes 1463 steps
  // instead of 2648 all at `integrator`'s, and its first guess still needs
  // no Newton step.
  double settle_rtol = 1e-6;
  double t_max = 2000.0;            // give up after this much model time
  // A return to the section matches an earlier one when every component
  // differs by at most tolerance * (1 + |x_j|).
  double return_tolerance = 1e-6;
  int max_multiplicity = 6;         // period-k returns looked for, k <= this
  // The trajectory counts as at rest when |f|_inf <= this * (1 + |x|_inf).
  double rest_speed = 1e-8;
  static IntegratorOptions default_integrator() {
    IntegratorOptions o;
    o.method = Method::Dopri5;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    return o;
  }
  void validate() const;
};

enum class TransientKind { Cycle, Equilibrium, Unresolved };
std::string transient_kind_name(TransientKind k);  // "cycle", "equilibrium", "unresolved"

struct TransientResult {
  TransientKind kind = TransientKind::Unresolved;
  std::string message;
  Vec x;                            // on the section (cycle); final state otherwise
  double period = 0;                // return time of the cycle
  int returns = 0;                  // section crossings per period (k of period-k)
  int section_component = -1;       // section: x[component] = level, rising
  double section_level = 0;
  double return_distance = 0;       // scaled distance of the matching returns
  double time = 0;                  // model time integrated
  long steps = 0;
};

TransientResult detect_oscillation(const Model& m, ConstVecRef start, const TransientOptions& o);

}  // namespace stsp
