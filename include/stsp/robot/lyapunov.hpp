#pragma once
// The largest Lyapunov exponent of the closed loop (network, weights, body
// and whatever it touches), by Benettin's method on two copies of the whole
// World: the reference and a copy displaced by d0, the copy reset to
// distance d0 along the current separation every `interval`, the exponent
// the mean growth rate ln(d / d0) / interval.
//
// Separation norm (dimensionless), summed over every robot and block:
//   network: (a Δx_i)² + Δu_i² + Δφ_i²  (a: the sigmoid's slope, so a Δx is
//            the change in the firing rate's argument);
//   each body: |Δposition|² / R² + |Δorientation angle|² [rad²]
//            + |Δvelocity|² (1 s / R)² + |Δangular velocity|² (1 s)²;
//   servo memory: (Δlast error / R)² + Δintegral².
// The environment's exact symmetries are neutral directions that would only
// add a slowly growing drift, so before measuring, the copy is moved onto
// the reference by the symmetry that matches them best: a shift (in the plane
// on open ground, any in air without gravity; one robot, no walls or blocks)
// and a turn about the vertical through the shell's centre; elsewhere
// nothing. The turn is exact at rest, in air (the yaw damping acts about the
// vertical, so other turns are not symmetries there) and for rolling without
// slip; ODE's friction pyramid has its edges along the world axes, so a robot
// that slips feels its heading and only quarter turns map the ground onto
// itself. Without the turn a resting robot's exponent would be the zero of
// its free heading; with or without it, C1 and the chaotic sets give the
// same exponents to 1e-3 (docs/robot-modes.md).
//
// Contacts make the flow only piecewise smooth, so the exponent is an
// empirical one; halving the step is its check.
#include <memory>
#include <string>
#include <vector>

#include "stsp/robot/world.hpp"

namespace stsp::robot {

enum class SymmetryReduction { None, GroundPlane, Free };
SymmetryReduction symmetry_reduction(const WorldConfig& c);
std::string reduction_name(SymmetryReduction r);  // none, plane+yaw, translation+yaw

struct ClosedLoopLyapunovOptions {
  double d0 = 1e-7;       // separation kept, in the norm above
  double interval = 1.0;  // renormalisation interval τ [s], a multiple of the step
  double start = 0;       // world time from which growth counts (before: alignment only) [s]
  int blocks = 10;        // the standard error comes from this many equal blocks
  void validate() const;
};

// The exponent is the slope of the least-squares line through the
// cumulative growth Σ ln(d / d0) against time; its standard error comes from
// the spread of the same slope in `blocks` equal consecutive blocks.
struct ClosedLoopLyapunovResult {
  double exponent = NAN;        // [1/s]
  double standard_error = NAN;  // [1/s]
  int renormalisations = 0;     // counted ones
  std::vector<double> block_exponents;
  std::vector<double> log_growth;  // ln(d / d0) of every counted interval
  SymmetryReduction reduction = SymmetryReduction::None;
};

// Distance of two snapshots of worlds of configuration `c` in the norm
// above, after moving `b` onto `a` by the reduction's symmetry.
double snapshot_distance(const WorldConfig& c, const WorldSnapshot& a, const WorldSnapshot& b,
                         SymmetryReduction reduction);

// Runs beside a reference World: construct it from the reference at the
// start, call after_step() after every step of the reference (it copies the
// reference's network parameters, so ramps apply to both), read result().
// The copy adds one World's cost; renormalising is a snapshot and a restore.
class ClosedLoopLyapunov {
 public:
  ClosedLoopLyapunov(const World& reference, const ClosedLoopLyapunovOptions& options);
  ~ClosedLoopLyapunov();
  ClosedLoopLyapunov(const ClosedLoopLyapunov&) = delete;
  ClosedLoopLyapunov& operator=(const ClosedLoopLyapunov&) = delete;

  // Throws NumericalError when the copy fails or the copies coincide.
  void after_step(const World& reference);
  ClosedLoopLyapunovResult result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stsp::robot
