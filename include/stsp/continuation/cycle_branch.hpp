#pragma once
// Pseudo-arclength continuation of periodic orbits in one named parameter,
// by orthogonal collocation (Gauss–Legendre points on an adaptive mesh, as
// AUTO does): the orbit is a piecewise polynomial, the phase is fixed by the
// integral condition against the previous orbit, and Newton's systems are
// condensed interval by interval and solved by orthogonal elimination of the
// cyclic chain, so unstable orbits with multipliers of 1e10 and more stay
// well-conditioned. The Floquet multipliers come from a periodic QR of the
// interval propagators (orbit/periodic_qr), never from a formed monodromy.
//
// Special points between accepted points, each refined by a secant
// (Illinois) iteration on its test function and reported only when the
// condition holds within the tolerance stored beside it:
//   LPC  fold of cycles: the tangent's parameter component vanishes;
//   PD   period doubling: a real multiplier through -1;
//   NS   Neimark–Sacker: a complex pair through the unit circle;
//   BPC  branch point: a real multiplier through +1 without a fold;
//   UZ   a requested parameter value (CycleContinuationOptions::at).
// A branch whose cycle shrinks onto an equilibrium ends at that Hopf point.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/integrate/integrator.hpp"
#include "stsp/orbit/floquet.hpp"

namespace stsp {

// A periodic orbit as its collocation polynomial: on [mesh_j, mesh_{j+1}]
// (mesh in units of the period) the state is the polynomial of degree
// `degree` through values.col(j) whose τ-derivative at the Gauss points is
// slopes.col(j * degree + k).
struct CollocationProfile {
  int degree = 0;
  Vec mesh;
  Mat values, slopes;
  double period = 0, parameter = 0;
  Vec state(double t) const;  // at time t (mod period)
};

struct CycleContinuationOptions {
  ContinuationOptions base;  // parameter, target, steps, window, max_points, max_turn
  int intervals = 60;        // mesh intervals per period (AUTO's NTST)
  // An orbit with a spatio-temporal symmetry x(t + T/k) = S x(t) (S a
  // permutation of the units: a rotating wave has k = N) is collocated on
  // one k-th of its period with y(T/k) = S y(0), on intervals / k intervals:
  // k times less work, and the symmetric Hopf point that ends such a branch
  // stays a simple one.
  bool use_symmetry = true;
  int degree = 4;            // Gauss points per interval (AUTO's NCOL)
  bool adapt_mesh = true;
  // The discretisation error shows in the trivial multiplier: where
  // |mu_trivial - 1| exceeds this, the mesh gets 1.5 times the intervals (up
  // to max_intervals per period) before the branch goes on.
  double mesh_tolerance = 1e-9;
  int max_intervals = 2400;
  // The start orbit is integrated with this (shooting, then sampling).
  IntegratorOptions integrator = default_integrator();
  // Newton: converged when the increment's max-norm is at most tolerance
  // times 1 + the solution's.
  double tolerance = 1e-10;
  int max_iterations = 16;
  // A nontrivial multiplier with |ln|mu|| above max(unit_band, 10 |mu_trivial - 1|)
  // is off the unit circle.
  double unit_band = 1e-8;
  // The branch ends (without failing) where the period reaches this.
  double max_period = INFINITY;
  // Parameter values at which a point is written exactly ("UZ").
  std::vector<double> at;
  // The cycle has shrunk onto an equilibrium when its L2 deviation from its
  // mean falls below this times 1 + |mean|.
  double end_amplitude = 2e-3;
  static IntegratorOptions default_integrator() {
    IntegratorOptions o;
    o.method = Method::Dopri5;
    o.rtol = 1e-11;
    o.atol = 1e-13;
    return o;
  }
  void validate() const;
};

struct CyclePoint {
  double p = 0, period = 0;
  Vec x0;                 // state at the start of the period
  double amplitude = 0;   // largest (max - min) / 2 over the period of a unit's first variable
  double deviation = 0;   // L2 norm over the period of x(t) - mean (0 at a Hopf point)
  // On a branch switched at a period doubling: the L2 norm over the period
  // of x(t + T/2) - x(t), relative to `deviation`; 0 where the doubled orbit
  // is the primary one traversed twice. NaN on other branches.
  double half_shift = NAN;
  double residual = 0;    // max-norm of the collocation equations
  FloquetResult floquet;  // from the periodic QR of the interval propagators
  int outside = 0;        // nontrivial multipliers off and outside the unit circle
  // max_j |P_j f(x_j) - f(x_j+1)| / max |f|: how far the interval
  // propagators map the flow direction from where the flow takes it.
  double local_error = 0;
  double tangent_p = 0;   // parameter component of the unit tangent
  int iterations = 0;     // Newton iterations of the corrector
  std::string type;       // "", "EP", or a special point's type
};

struct CycleSpecialPoint {
  std::string type;                // LPC, PD, NS, BPC, UZ
  CyclePoint point;
  std::complex<double> critical;   // the multiplier on the unit circle (UZ: the leading one)
  // How far the defining condition is from exact: ||mu| - 1| for PD, NS and
  // BPC, |mu - 1| for LPC (two multipliers meet at 1 there, so it is only
  // accurate to the square root of the trivial multiplier's error).
  double distance = 0;
  double tolerance = 0;            // the bound `distance` met
  int multiplicity = 1;            // multipliers (pairs for NS) on the circle at once
  CollocationProfile orbit;        // for starting other branches here
  // The branch's unit tangent there (period and parameter hold dT/ds, dp/ds).
  CollocationProfile tangent;
};

// Where a cycle branch ended on an equilibrium.
struct CycleHopfEnd {
  double p_extrapolated = 0;       // where the branch's deviation extrapolates to 0
  double period_extrapolated = 0;
  SpecialPoint hopf;               // the equilibrium's Hopf point met there
  int pattern_copies = 1;          // symmetry copies of that equilibrium
  std::string pattern;             // its symmetry pattern ("3", "2+1", ...)
};

// Where a branch switched at a period doubling rejoined a primary branch:
// its two halves became one orbit traversed twice (half_shift -> 0), at a
// period doubling of the primary branch.
struct CycleDoublingEnd {
  double p_extrapolated = 0;       // where half_shift extrapolates to 0
  double period_extrapolated = 0;  // the primary orbit's period there (half the doubled one)
  double half_shift = 0;           // of the last point computed
  // Of the last point: the distance from 1 of the nontrivial multiplier
  // nearest to it (the primary's -1, squared; 0 at the end).
  double multiplier_distance = 0;
};

struct CycleBranch {
  std::string parameter;
  std::vector<CyclePoint> points;
  std::vector<CycleSpecialPoint> special;
  std::optional<CycleHopfEnd> hopf_end;
  std::optional<CycleDoublingEnd> doubling_end;
  CollocationProfile last;         // the last orbit computed (to restart from)
  bool completed = false, failed = false;
  std::string status;
  std::vector<std::string> notes;  // candidates rejected by their check
  int steps = 0;                   // accepted continuation steps
  int factorizations = 0;          // condensed Jacobians formed
  int intervals = 0, degree = 0;   // of the collocated part of the period
  int symmetry_order = 1;          // k: one k-th of the period was collocated
};

// From an orbit guess (x0 near the orbit, period near T) at the model's
// current parameter value. Never throws for numerical trouble: the branch
// so far is returned with the reason.
CycleBranch continue_cycle(const Model& m, ConstVecRef x0, double period,
                           const CycleContinuationOptions& opts);

// From a Hopf point of an equilibrium branch (the model's parameter is set
// to the Hopf point's). At a Hopf point of multiplicity 2 of a state fixed
// by the cyclic permutation of the units (the Z3-symmetric equilibrium of
// three units), the start is the rotating wave: the combination of the two
// critical eigenvectors that the permutation multiplies by exp(2πi/N).
CycleBranch continue_cycle_from_hopf(const Model& m, const SpecialPoint& hopf,
                                     const CycleContinuationOptions& opts);

// From a special point of a cycle branch: at PD onto the period-doubled
// branch, at BPC onto the crossing branch. `direction` (+1 or -1) picks the
// side of the new branch.
CycleBranch continue_cycle_from_special(const Model& m, const CycleSpecialPoint& sp,
                                        const CycleContinuationOptions& opts,
                                        int direction = 1);

}  // namespace stsp
