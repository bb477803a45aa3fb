#pragma once
// Equilibria of a Model: damped Newton with the analytic Jacobian from a
// seeded set of starts, deduplicated both as states and up to the model's
// permutation symmetry, each with its Jacobian's spectrum and a verdict.
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"

namespace stsp {

using CVec = Eigen::VectorXcd;

struct NewtonOptions {
  double ftol = 1e-9;   // max-norm of f accepted at convergence
  double xtol = 1e-11;  // relative max-norm of the last Newton step
  int max_iterations = 60;
  void validate() const;  // throws InputError naming the bad option
};

struct NewtonResult {
  bool converged = false;
  Vec x;
  double residual = 0;  // max-norm of f(x)
  int iterations = 0;
  std::string reason;   // why it failed (empty when converged)
};

// Damped Newton on f(x) = 0 (backtracking on |f|); never throws on a
// singular Jacobian or a non-finite value, it reports them in `reason`.
NewtonResult newton_equilibrium(const Model& m, ConstVecRef x0, const NewtonOptions& opts = {});

// Spectrum of a Jacobian, sorted by decreasing real part, and what it says.
struct Spectrum {
  CVec eigenvalues;
  int unstable = 0;         // eigenvalues with Re > tolerance
  int unstable_complex = 0; // of which non-real (counted individually)
  std::string stability;    // "stable", "unstable" or "marginal"
};
// `rel_tol` scales with the spectral radius: |Re λ| below it is "marginal".
Spectrum analyse_spectrum(const Mat& J, double rel_tol = 1e-9);

// Permutation symmetry of states of a model with units() > 0: unit i holds
// variables v * units() + i.
struct SymmetryInfo {
  std::string pattern;      // sizes of the groups of equal units, e.g. "3", "2+1", "1+1+1"
  std::int64_t copies = 1;  // distinct permuted copies: N! / prod(group size!)
};
SymmetryInfo symmetry_of(const Model& m, ConstVecRef x, double tol);
// The state with its units sorted into a canonical order (identity if units() == 0).
Vec canonical_permutation(const Model& m, ConstVecRef x);
// States equal within tol * (1 + max|a|) in the max-norm.
bool same_state(ConstVecRef a, ConstVecRef b, double tol);

struct Equilibrium {
  Vec x;
  double residual = 0;
  int iterations = 0;
  int seed_index = -1;     // first seed that converged to it
  int hits = 0;            // seeds that converged to it
  Spectrum spectrum;
  int symmetry_class = 0;  // equilibria with equal class are permutations of each other
  SymmetryInfo symmetry;
};

struct EquilibriaOptions {
  NewtonOptions newton;
  double dedup_tol = 1e-7;  // relative, for "same equilibrium"
  void validate() const;
};

struct EquilibriaResult {
  std::vector<Equilibrium> equilibria;  // sorted by class, then state
  int seeds = 0, converged = 0, classes = 0;
  std::vector<std::string> failures;    // one reason per failed seed (deduplicated)
};

// Seeds: for the STSP network, states with u and φ at their equilibrium
// values given x (so only x is guessed), covering symmetric (all x equal),
// one-winner / one-loser and fully asymmetric patterns over the range the
// potentials can reach; for other models, the default start, the origin and
// pseudo-random points. Deterministic in `seed`.
std::vector<Vec> equilibrium_seeds(const Model& m, int count, std::uint64_t seed);

EquilibriaResult find_equilibria(const Model& m, const std::vector<Vec>& seeds,
                                 const EquilibriaOptions& opts = {});

}  // namespace stsp
