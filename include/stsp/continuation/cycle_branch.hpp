#pragma once
// Pseudo-arclength continuation of periodic orbits in one named parameter,
// on the shooting residual of stsp/orbit.hpp (phase anchor moved to each
// accepted orbit), with Floquet multipliers at every point and detection of
// the points where a nontrivial multiplier crosses the unit circle: at +1 a
// fold of cycles ("LPC", when the branch turns in the parameter) or a branch
// point of cycles ("BPC"), at -1 a period doubling ("PD"), as a complex pair
// a Neimark-Sacker (torus) point ("NS"). Each is located by bisection on the
// count of multipliers outside the unit circle (folds on the sign of the
// tangent's parameter component). A branch can start from a Hopf point of an
// equilibrium branch.
#include <string>
#include <vector>

#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/orbit/attractor.hpp"

namespace stsp {

struct CycleContinuationOptions {
  ContinuationOptions base;  // parameter, target, steps, window (newton_tol unused)
  int segments = 1;
  IntegratorOptions integrator = ShootingOptions::default_integrator();
  // Corrector: |r|_inf <= tolerance * (1 + |x_0|_inf).
  double tolerance = 1e-8;
  int max_iterations = 8;
  // Nontrivial multipliers with |mu| > 1 + max(unit_band, 10 |mu_trivial - 1|)
  // count as outside the unit circle.
  double unit_band = 1e-7;
  // The branch ends (without failing) when the amplitude falls below this
  // times 1 + |x_0|_inf: the cycle is shrinking onto an equilibrium, i.e. a
  // Hopf point, where the shooting problem degenerates.
  double min_amplitude = 1e-3;
  void validate() const;
};

struct CyclePoint {
  double p = 0, period = 0;
  Vec x0;                 // orbit point on the phase plane
  double amplitude = 0;   // largest (max - min) / 2 over one period of a unit's first variable
  double residual = 0;
  FloquetResult floquet;
  int outside = 0;        // nontrivial multipliers outside the unit circle
  double tangent_p = 0;
  int iterations = 0;
  std::string type;       // "", "EP", or a special point's type
};

struct CycleSpecialPoint {
  std::string type;               // LPC, BPC, PD, NS
  CyclePoint point;
  std::complex<double> critical;  // the multiplier closest to the unit circle
};

struct CycleBranch {
  std::string parameter;
  std::vector<CyclePoint> points;
  std::vector<CycleSpecialPoint> special;
  bool completed = false, failed = false;
  std::string status;
};

// From an orbit guess (x0 near the orbit, period near T): shoots to converge
// at the model's current parameter value, then continues. Never throws for
// numerical trouble (the branch so far is returned with the reason).
CycleBranch continue_cycle(const Model& m, ConstVecRef x0, double period,
                           const CycleContinuationOptions& opts);

// An orbit guess next to a Hopf point: the equilibrium plus `radius` (max-norm)
// times the real part of the critical eigenvector; its period is 2π/ω.
Vec hopf_cycle_guess(const Model& m, const SpecialPoint& hopf, double radius);

}  // namespace stsp
