#pragma once
// Two-parameter continuation of folds (LPC), period doublings (PD) and
// Neimark–Sacker points (NS) of periodic orbits, by single shooting: the
// network is small (9 states), so the monodromy and dense bordered solves
// are cheap.
//
// Unknowns u = (x0, T, p, q), and for NS κ. Equations:
//   φ(x0, T; p, q) - x0 = 0                   (n)
//   f(x_ref) · (x0 - x_ref) = 0               (phase; x_ref the last accepted x0)
//   g = 0                                     (the bifurcation condition)
// g comes from the bordered system [[A, b], [cᵀ, 0]] [v; g] = [0; 1]:
//   LPC: A = [[M - I, f(φ)], [f(x_ref)ᵀ, 0]]  ((n+1) x (n+1), singular at a
//        double multiplier 1);
//   PD:  A = M + I                            (n x n, singular at a multiplier -1),
//   NS:  A = M² - 2κM + I                     (n x n, of rank n - 2 where M has the
//        pair κ ± i sqrt(1 - κ²) on the unit circle); b, c are n x 2 and G is
//        2 x 2, two of whose entries are the equations (Govaerts' minimally
//        augmented system for Neimark–Sacker points of maps),
// M the monodromy from the variational flow; b, c the singular vectors of A
// for its smallest singular value(s), renewed at every accepted point. The
// Jacobian is analytic up to the model's second derivatives: φ's columns in
// (p, q) from the variational flow with df/dp, g's row as -w·A' v with w the
// adjoint bordered solution and A' from the second variation of the flow in
// the direction of v (src/continuation/second_variation.hpp), where D²f comes
// from central differences of the analytic Jacobian and of df/dp.
//
// The multipliers of every point come from a periodic QR of the flow's
// factors over the period (as `stsp orbit --multipliers`), never from the
// eigenvalues of the formed monodromy. Codimension-two points are rows of
// their own where one more multiplier arrives at +1 or -1: on LPC curves
// "LPPD" (fold-flip, a multiplier at -1); on PD curves "LPPD" (a second one
// at +1) and "R2" (1:2 resonance, a second one at -1); on NS curves "R2",
// where the pair meets at -1 (κ = -1) and the curve goes on as a neutral
// saddle of the Poincaré map (real μ, 1/μ, |κ| > 1). The test function,
// Re of the mean of the multipliers nearest +-1 minus +-1, changes sign
// between points; its root is refined by the Illinois secant along the
// arclength and reported only where |check| <= check_tolerance.
#include <cmath>
#include <string>
#include <vector>

#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/cycle_branch.hpp"

namespace stsp {

struct CycleCurvePoint {
  double p = 0, q = 0, period = 0;
  Vec x0;
  double residual = 0;            // max-norm of φ - x0 and the phase condition
  double g = 0;                   // the bordered test function (NS: the larger entry)
  double kappa = NAN;             // NS: the unknown κ, cos of the critical pair's angle
  // PD: |mu_trivial - 1| and |mu + 1| of the multiplier nearest -1. NS:
  // |mu_trivial - 1| and max(|μ1 μ2 - 1|, |μ1 + μ2 - 2κ|) of the pair
  // nearest the roots κ ± sqrt(κ² - 1) (complex on the circle, real at a
  // neutral saddle): modulus and angle. LPC:
  // the two multipliers nearest 1 form a Jordan block, split by about the
  // square root of the monodromy's error; trivial_distance is |their mean - 1|
  // (accurate to that error), critical_distance half their separation.
  double trivial_distance = 0;
  double critical_distance = 0;
  // The bound critical_distance is checked against: what the accuracy of the
  // monodromy (shown by trivial_distance) allows for a simple multiplier at
  // -1 (PD) or for the split of a Jordan block at 1 (LPC).
  double tolerance = 0;
  // The Floquet multipliers from a periodic QR of the monodromy's factors
  // over the period (the orbit code's method), by decreasing modulus; the
  // checks above are taken from them.
  Eigen::VectorXcd multipliers;
  // A codimension-two point: what vanishes there (check_name), its value
  // and the bound it met. NaN on other rows.
  std::string check_name;
  double check = NAN, check_tolerance = NAN;
  std::string type;               // "", "EP" end, "UZ", or a codimension-two label
};

struct CycleCurve {
  std::string type, parameter, vary;
  std::vector<CycleCurvePoint> points;
  std::vector<std::string> notes;  // codimension-two candidates rejected by their check
  bool completed = false, failed = false;
  std::string status;
};

// Follows the curve of opts.type ("LPC", "PD" or "NS") through sp, a special point
// of that type on a cycle branch in opts.parameter of m (whose value of
// opts.vary is the start's), until opts.vary reaches opts.target; points
// exactly at opts.at ("UZ") and the codimension-two points above, in the
// order of the curve. Never throws for numerical trouble.
CycleCurve continue_cycle_curve(const Model& m, const CycleSpecialPoint& sp,
                                const CurveOptions& opts,
                                const IntegratorOptions& integrator =
                                    CycleContinuationOptions::default_integrator());

// The equations' residual and Jacobian at u = (x0, T, p, q[, κ]): exposed
// for the test of the analytic blocks against finite differences of the
// whole map. F holds every entry of G (column-major): n + 2 rows, NS n + 5.
struct CycleCurveSystem {
  Vec F;
  Mat J;   // F's rows x (n + 3), NS (n + 4)
};
CycleCurveSystem cycle_curve_system(const Model& m, const std::string& type,
                                    const std::string& parameter, const std::string& vary,
                                    ConstVecRef u, ConstVecRef x_ref, const Mat& b, const Mat& c,
                                    const IntegratorOptions& integrator, bool finite_differences);

}  // namespace stsp
