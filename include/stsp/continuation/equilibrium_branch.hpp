#pragma once
// Pseudo-arclength continuation of equilibria in any named parameter of a
// Model, with adaptive steps and detection of Hopf points, folds (limit
// points) and branch points, each located by bisection on its test function.
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stsp/equilibria/equilibrium.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct ContinuationOptions {
  std::string parameter;    // a name from Model::parameter_names()
  double target = 0;        // stop when the parameter reaches it
  // Arclength is measured in (x, p / σ) with σ = |target - p0| / 10: the
  // whole parameter range is 10 units, whatever the parameter's size.
  double ds = 0;            // first step (0: 0.05)
  double ds_min = 0;        // smallest step before giving up (0: ds_max * 1e-8)
  double ds_max = 0;        // largest step (0: 0.5)
  int max_points = 5000;
  // The branch stops (without failing) when the parameter leaves
  // [p_min, p_max]; NaN: the start-to-target interval widened by its length
  // on both sides, which is where a branch that folded back is abandoned.
  double p_min = NAN, p_max = NAN;
  double newton_tol = 1e-9;   // max-norm of f at a corrected point
  int newton_max_iterations = 10;
  double max_turn = 0.3;      // largest angle between successive tangents [rad]
  double locate_tol = 1e-11;  // relative arclength accuracy of special points
  std::vector<double> at;     // parameter values at which a point is written exactly ("UZ")
  // Called after every accepted point with how far the branch has come: the
  // largest share so far of the way from the start to target, in [0, 1]
  // (a branch may end before it, at a Hopf end or a period limit).
  std::function<void(double)> progress;
  void validate() const;      // throws InputError naming the bad option
  // The run from the model's value of `parameter` to `target`: a different,
  // valid value of the parameter whose window (see p_min) is finite. Throws
  // InputError naming the value; callers check it before any work.
  void check_range(const Model& m) const;
};

// One point of an equilibrium branch: the equilibrium at parameter value p
// (iterations: the corrector's).
struct EquilibriumPoint : Equilibrium {
  double p = 0;
  double tangent_p = 0;  // parameter component of the unit tangent
  std::string type;      // "" regular, "EP" end point, or a special point's type
};

// A located special point. Types: "H" Hopf (a complex pair crosses the
// imaginary axis; `multiplicity` pairs at once on a symmetric state), "LP"
// fold (the parameter's turning point), "BP" branch point (a real
// eigenvalue crosses zero without a fold, e.g. a symmetry-breaking
// pitchfork; `multiplicity` at once where a symmetry makes it double), "UZ"
// a requested parameter value. Crossings are found from the count of
// eigenvalues in the right half plane together with the sign of det J, so
// neutral saddles (real pairs λ, -λ) never fire them, equivariant Hopf
// points with double pairs are not missed (a bialternate product would miss
// those: its factor 2 Re λ appears squared), and a pair and a real
// eigenvalue crossing within one step are told apart. Each is located by a
// secant iteration on the real part of its eigenvalue (or of its cluster's
// mean) and reported only where |critical_re| <= tolerance.
struct SpecialPoint {
  std::string type;
  EquilibriumPoint point;
  int after_index = 0;     // lies between branch points after_index and after_index + 1
  double critical_re = 0;  // real part of the critical eigenvalue(s): the location check
  double tolerance = 0;    // the bound |critical_re| met
  double omega = 0;        // Hopf: imaginary part of the critical pair (angular frequency)
  int multiplicity = 1;    // eigenvalues (pairs for H) on the axis at once
  Vec tangent;             // the branch's unit tangent there, (dx, dp) / |(dx, dp)|
};

struct EquilibriumBranch {
  std::string parameter;
  std::vector<EquilibriumPoint> points;
  std::vector<SpecialPoint> special;
  std::vector<std::string> notes;  // candidates rejected by their check
  bool completed = false;  // reached the target
  bool failed = false;     // stopped by a numerical failure (not by folding away or max_points)
  std::string status;      // "reached target" or why it stopped
};

// Starts with Newton at the model's current parameter value from x0 (which
// only needs to be close to an equilibrium) and continues towards
// opts.target. Never throws for numerical trouble: the branch so far is
// returned with the reason in `status`.
EquilibriumBranch continue_equilibrium(const Model& m, ConstVecRef x0,
                                       const ContinuationOptions& opts);

// The branch crossing the one through the branch point bp (a "BP" of a
// previous continuation in the same parameter): the null space of [f_x f_p]
// is two-dimensional there, and the new branch leaves along its direction
// orthogonal to bp.tangent; direction (+1 or -1) picks the side.
EquilibriumBranch continue_equilibrium_from_bp(const Model& m, const SpecialPoint& bp,
                                               const ContinuationOptions& opts, int direction = 1);

// The Hopf point of the equilibrium near x_guess whose critical pair has a
// frequency near omega_guess, closest to p_guess in the named parameter: a
// secant iteration in the parameter on the real part of that pair (a double
// pair of a symmetric state is one root), with Newton for the equilibrium at
// each value; p_step is the first secant step. nullopt without convergence.
std::optional<SpecialPoint> locate_hopf(const Model& m, const std::string& parameter,
                                        ConstVecRef x_guess, double p_guess, double omega_guess,
                                        double p_step);

}  // namespace stsp
