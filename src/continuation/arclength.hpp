#pragma once
// Pseudo-arclength building blocks shared by the equilibrium and the
// periodic-orbit continuation: N equations F(Y) = 0 in N + 1 unknowns Y whose
// last component is the (scaled) parameter.
#include <algorithm>
#include <functional>
#include <optional>
#include <utility>

#include "stsp/model/model.hpp"

namespace stsp::detail {

// F(Y) and, when A is non-null, the N x (N+1) Jacobian dF/dY. Returns false
// when Y is outside the valid domain or a value is not finite.
using ArcEval = std::function<bool(const Vec& Y, Vec& F, Mat* A)>;

// Unit null vector of dF/dY at Y, oriented along `ref`.
std::optional<Vec> arclength_tangent(const ArcEval& eval, const Vec& Y, const Vec& ref);

struct Corrected {
  Vec y;
  int iterations = 0;   // Jacobian evaluations
  double residual = 0;  // max-norm of F at y
};

// Newton on F(Y) = 0, t·(Y - base) = s from base + s t; converged when the
// max-norm of F is at most tol after at least one step.
std::optional<Corrected> arclength_correct(const ArcEval& eval, const Vec& base, const Vec& t,
                                           double s, double tol, int max_it);

// The step and corrector options that equilibrium branches and curves share.
struct ArclengthSteps {
  double ds, ds_min, ds_max;
  int max_points;
  double newton_tol;
  int newton_max_iterations;
  double max_turn, locate_tol;
};
// Throws InputError "<what> <name> = <value> is invalid" for the first bad one.
void check_arclength_steps(const char* what, const ArclengthSteps& s);

// The progress a branch reports: the largest share so far of the way from
// p0 to target that it has covered, passed on whenever it grows by a
// percent or more (a branch that folds back does not move it back).
class ProgressShare {
 public:
  ProgressShare(double p0, double target, std::function<void(double)> report)
      : p0_(p0), target_(target), report_(std::move(report)) {}
  void at(double p) {
    if (!report_ || target_ == p0_) return;
    const double share = std::clamp((p - p0_) / (target_ - p0_), 0.0, 1.0);
    if (share >= best_ + 0.01 || (share == 1.0 && best_ < 1.0)) {
      best_ = share;
      report_(share);
    }
  }

 private:
  double p0_, target_, best_ = -1.0;
  std::function<void(double)> report_;
};

// Bisection for where `same(s)` turns false in (lo, hi], given same(lo) and
// !same(hi); returns the final bracket.
template <class Same>
std::pair<double, double> bisect(double lo, double hi, double tol, Same same) {
  for (int k = 0; k < 200 && hi - lo > tol; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (same(mid)) lo = mid;
    else hi = mid;
  }
  return {lo, hi};
}

}  // namespace stsp::detail
