#pragma once
// The attractor reached from a start (transient, then shooting + Floquet +
// character for a cycle, or Newton + spectrum for an equilibrium), and a
// census of attractors from many starts.
//
// Typical use:
//   AttractorResult a = find_attractor(model, start, OrbitOptions{});
//   if (a.kind == AttractorKind::Cycle) { a.orbit.period; a.floquet.exponents; }
#include <cstdint>
#include <string>
#include <vector>

#include "stsp/core/random.hpp"
#include "stsp/equilibria/equilibrium.hpp"
#include "stsp/orbit/character.hpp"
#include "stsp/orbit/floquet.hpp"
#include "stsp/orbit/krylov_shooting.hpp"
#include "stsp/orbit/shooting.hpp"
#include "stsp/orbit/transient.hpp"

namespace stsp {

struct OrbitOptions {
  TransientOptions transient;
  ShootingOptions shooting;
  int samples = 1200;               // per period, for the character
  double symmetry_tolerance = 1e-5;
  double equilibrium_tolerance = 1e-10;
  // Dense shooting + all multipliers, or matrix-free shooting + the
  // krylov.leading multipliers (Auto: by the state dimension).
  ShootingPath path = ShootingPath::Auto;
  KrylovOptions krylov;
  void validate() const;
};

enum class AttractorKind { Cycle, Equilibrium, Unresolved, Failed };
std::string attractor_kind_name(AttractorKind k);  // "cycle", "equilibrium", "unresolved", "failed"

struct AttractorResult {
  AttractorKind kind = AttractorKind::Failed;
  std::string message;              // why it failed / is unresolved; "ok" otherwise
  // The path taken (Dense or MatrixFree, never Auto) and, for MatrixFree,
  // how many leading multipliers floquet holds.
  ShootingPath path = ShootingPath::Dense;
  int leading = 0;
  TransientResult transient;
  ShootingResult orbit;             // Cycle
  FloquetResult floquet;            // Cycle
  OrbitCharacter character;         // Cycle
  Equilibrium equilibrium;          // Equilibrium
};

// Transient, then shooting + Floquet + character for a cycle, or Newton +
// eigenvalues for an equilibrium. Never throws NumericalError: a failure is
// kind Failed with the reason (InputError still propagates).
AttractorResult find_attractor(const Model& m, ConstVecRef start, const OrbitOptions& o);

// K random starts (stsp/core/random.hpp: the same on every platform). STSP
// network: x uniform in its absorbing interval [-(N-1) z0 U_max / Γ, w0 / Γ],
// u in [1, U_max], φ in [0, 1]. Other models: each variable uniform in
// x_default ± max(1, |x_default|). The seed form draws from stream {} of seed.
std::vector<Vec> random_initial_states(const Model& m, int count, std::uint64_t seed);
std::vector<Vec> random_initial_states(const Model& m, int count, Random& rng);

// Same cycle or equilibrium up to the model's permutation symmetry.
bool same_attractor(const Model& m, const AttractorResult& a, const AttractorResult& b,
                    double tolerance = 1e-4);

struct AttractorClass {
  AttractorResult representative;   // the first start that reached it
  std::vector<int> starts;          // indices of the starts that reached it
};

// Distinct attractors reached from the starts, in order of first appearance;
// unresolved and failed runs form classes of their own kind (one per reason
// for failures).
std::vector<AttractorClass> attractor_census(const Model& m, const std::vector<Vec>& starts,
                                             const OrbitOptions& o);

}  // namespace stsp
