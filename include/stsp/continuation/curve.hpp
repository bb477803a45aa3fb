#pragma once
// Two-parameter continuation of codimension-one bifurcations of equilibria:
// curves of Hopf points (H) and folds (LP) in a plane of two named
// parameters, started from a special point of a one-parameter branch, with
// the codimension-two points their test functions show located on them.
//
// The curves solve the standard extended systems by Newton and
// pseudo-arclength steps:
//   LP: f(x; p) = 0, J v = 0, c·v = 1                     (2n + 1 equations)
//   H:  f(x; p) = 0, (J^2 + κ I) v = 0, c·v = 1, d·v = 0   (2n + 2)
// in the unknowns (x, v) or (x, v, κ) and both parameters. κ = ω^2 at a Hopf
// point; the H system stays regular where κ passes zero, a Bogdanov-Takens
// point, and goes on along neutral saddles (real eigenvalues ±sqrt(-κ)), which
// the curve's points mark (`neutral_saddle`). Their Jacobians
// need the second derivatives of f; these are central differences of the
// model's analytic Jacobian (d/dε J(x + ε a) is the matrix of B(a, ·)).
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/equilibria/spectrum.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct CurveOptions {
  std::string type;        // "H" or "LP"; cycles: "LPC", "PD" or "NS"
  std::string parameter;   // the one-parameter branch's parameter (the first of the plane)
  std::string vary;        // the second parameter
  double target = 0;       // stop when `vary` reaches it
  // Arclength in (state, p / σ) with σ = |target - vary0| / 10, as for branches.
  double ds = 0, ds_min = 0, ds_max = 0;  // 0: 0.05, ds_max * 1e-8, 0.5
  int max_points = 2000;
  double newton_tol = 1e-10;
  int newton_max_iterations = 10;
  double max_turn = 0.3;       // largest angle between successive tangents [rad]
  double locate_tol = 1e-11;   // relative arclength accuracy of codimension-two points
  std::vector<double> at;      // values of `vary` at which a point is written exactly ("UZ")
  // Called with the largest share so far of the way from the start's `vary`
  // to target, in [0, 1] (the cycle curves; the equilibrium curves take
  // milliseconds).
  std::function<void(double)> progress;
  void validate() const;       // throws InputError naming the bad option
};

struct CurvePoint {
  double p = 0;       // the first parameter
  double q = 0;       // the second (`vary`)
  Vec x;
  double omega = 0;   // H: the critical pair's frequency sqrt(κ); LP and neutral saddles: 0
  double kappa = NAN; // H: the unknown κ (ω^2, or -μ^2 at a neutral saddle); LP: NaN
  bool neutral_saddle = false;  // H with κ <= 0: real eigenvalues ±sqrt(-κ), not a Hopf point
  // Max-norm of the extended system at the corrected point.
  double residual = 0;
  // The defining condition checked on the spectrum: H, half the sum of the
  // two eigenvalues with λ^2 closest to -κ (the real part of the pair ±iω,
  // or how far a neutral saddle's ±μ are from opposite); LP, the real
  // eigenvalue closest to zero.
  double critical_re = 0;
  // H: first Lyapunov coefficient l1 (Kuznetsov's normalisation, <q,q> = 1);
  // LP: the fold's normal-form coefficient a = <p, B(q,q)> / 2 (<p,q> = 1,
  // <q,q> = 1). NaN where it could not be computed.
  double coefficient = NAN;
  Spectrum spectrum;
  std::string type;   // "" regular, "EP" end, or a codimension-two label, "UZ"
};

// A codimension-two point located on a curve. Types: on LP curves "BT"
// (a second real eigenvalue at zero), "ZH" (a pair on the imaginary axis)
// and "CP" (cusp, a = 0); on H curves "BT" (κ = 0, where the Hopf points go
// over into neutral saddles), and between Hopf points (κ > 0) "ZH" (a real
// eigenvalue at zero), "HH" (a second pair on the imaginary axis) and "GH"
// (generalised Hopf, l1 = 0).
// Located by the Illinois secant on the test function along the arclength
// and reported only where |check| <= tolerance.
struct Codim2Point {
  std::string type;
  CurvePoint point;
  int after_index = 0;
  std::string check_name;  // what `check` measures, e.g. "Re lambda_2"
  double check = 0;
  double tolerance = 0;
};

struct BifurcationCurve {
  std::string type, parameter, vary;
  std::vector<CurvePoint> points;
  std::vector<Codim2Point> special;
  std::vector<std::string> notes;  // candidates rejected by their check
  bool completed = false;  // `vary` reached the target
  bool closed = false;     // the curve came back to its start
  bool failed = false;     // stopped by a numerical failure
  std::string status;
};

// Follows the curve through `start`, a special point of type opts.type ("H"
// or "LP") of a branch in opts.parameter of the model m (whose value of
// opts.vary is the start's). A Hopf point whose pair is double (a symmetric
// state's equivariant Hopf point, multiplicity > 1) has a two-dimensional
// critical eigenspace and no curve of simple Hopf points through it: it is
// refused with an InputError. Never throws for numerical trouble: the curve
// so far is returned with the reason in `status`.
BifurcationCurve continue_curve(const Model& m, const SpecialPoint& start,
                                const CurveOptions& opts);

// Normal-form coefficients at an equilibrium x of m, with the multilinear
// forms B and C from central differences of the analytic Jacobian:
// the first Lyapunov coefficient of a Hopf point with frequency omega
// (Kuznetsov, Elements of Applied Bifurcation Theory, eq. (3.20) for R^n:
// l1 = Re[<p, C(q,q,q̄)> - 2<p, B(q, A^-1 B(q,q̄))> + <p, B(q̄, (2iω - A)^-1 B(q,q))>] / (2ω),
// A q = iω q, A^T p = -iω p, <p,q> = <q,q> = 1); and the fold coefficient a.
std::optional<double> first_lyapunov_coefficient(const Model& m, ConstVecRef x, double omega);
std::optional<double> fold_coefficient(const Model& m, ConstVecRef x);

}  // namespace stsp
