#pragma once
// Periodic orbits by single / multiple shooting, solved with Ceres on the
// analytic shooting Jacobian (the VariationalFlow: CVODES forward
// sensitivities, or the variational equations with Dopri5). ShootingProblem gives the residual, its
// Jacobian and its derivative with respect to a named parameter (for
// continuation); shoot() solves from a guess.
#include <string>
#include <vector>

#include "stsp/integrate/variational_flow.hpp"
#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

// Unknowns z = (x_0, ..., x_{m-1}, T): the m segment starts and the period;
// segment k runs for T/m. Residual (size m n + 1):
//   r_k = φ(x_k, T/m) - x_{k+1 mod m}            (k = 0..m-1)
//   r_phase = ν·(x_0 - p)                        (anchor phase condition)
// The phase condition is the hyperplane through a point p of the guessed
// orbit normal to the flow there, ν = f(p)/|f(p)|: a single linear equation,
// transversal to the orbit near p, valid for any model, and the standard
// choice for continuation (p, ν from the previous orbit).
class ShootingProblem {
 public:
  ShootingProblem(const Model& m, int segments, const IntegratorOptions& opts,
                  std::string parameter = "");
  int dim() const { return n_; }
  int segments() const { return m_; }
  int size() const { return n_ * m_ + 1; }

  void set_phase_anchor(ConstVecRef point, ConstVecRef normal);  // normal is normalised
  const Vec& anchor_point() const { return anchor_; }
  const Vec& anchor_normal() const { return normal_; }

  Vec pack(const Mat& states, double period) const;  // states: n x m
  Mat states(ConstVecRef z) const;                     // n x m
  double period(ConstVecRef z) const { return z[size() - 1]; }

  // jacobian: size x size, dr/dz; dr_dp: dr/dp for the named parameter;
  // segment_jacobians: the m matrices dφ(x_k, T/m)/dx_k; monodromy_factors:
  // the VariationalFlow factors of all segments in order (their product,
  // last leftmost, is the monodromy). Throws NumericalError.
  void evaluate(ConstVecRef z, VecRef residual, Mat* jacobian = nullptr, Vec* dr_dp = nullptr,
                std::vector<Mat>* segment_jacobians = nullptr,
                std::vector<Mat>* monodromy_factors = nullptr);
  VariationalFlow& flow() { return flow_; }

 private:
  const Model& model_;
  int n_, m_;
  VariationalFlow flow_;
  Vec anchor_, normal_, f_;
  Mat identity_;
};

struct ShootingOptions {
  int segments = 1;                 // 1 = single shooting
  IntegratorOptions integrator = default_integrator();
  // Converged when |r|_2 <= tolerance * (1 + |x_0|_inf): the residual is a
  // state difference, so the bound is relative to the size of the state.
  double tolerance = 1e-9;
  int max_iterations = 40;
  // Failure when the period leaves [T_guess / (1 + f), T_guess (1 + f)].
  double max_period_change = 0.5;
  // A converged orbit whose |f(x_0)| is below this (relative to 1 + |x_0|)
  // has collapsed onto an equilibrium and is reported as a failure.
  double min_speed = 1e-6;
  std::string parameter;            // optional: also compute d r / d parameter
  // RKF78 (variational equations) by default: on the STSP network one
  // period costs half of Dopri5's and 1/50 of CVODES sensitivities'. Dopri5
  // and Bdf / Adams (CVODES forward sensitivities) are the alternatives;
  // the tests check all of them agree.
  static IntegratorOptions default_integrator() {
    IntegratorOptions o;
    o.method = Method::Rkf78;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    return o;
  }
  void validate() const;  // throws InputError naming the bad option
};

struct ShootingResult {
  bool converged = false;
  std::string message;              // "converged" or why not
  std::string termination;          // Ceres termination type
  Mat states;                       // n x m segment starts; column 0 on the phase plane
  double period = 0;
  double residual_norm = 0;         // |r|_2 at the final point
  double tolerance_used = 0;        // the bound |r|_2 was compared with
  int iterations = 0;               // Ceres iterations (matrix-free: Newton steps)
  std::string path = "dense";       // "dense" (Ceres) or "matrix-free" (krylov_shooting.hpp)
  long products = 0;                // matrix-free: monodromy-vector products of GMRES
  int evaluations = 0;              // shooting-map evaluations (with or without Jacobian)
  long steps = 0;                   // integrator steps, all evaluations
  Mat monodromy;                    // n x n, at the final point
  // The monodromy as a product of well-conditioned factors (VariationalFlow), for
  // Floquet multipliers far below the round-off of the largest one.
  std::vector<Mat> monodromy_factors;
  // With ShootingOptions::parameter: the tangent of the orbit family at fixed
  // phase condition, dz/dp = -(dr/dz)^{-1} dr/dp, split into dT/dp and dx_0/dp.
  double dperiod_dparam = 0;
  Vec dstate_dparam;
  Vec anchor_point, anchor_normal;  // the phase condition used
  Vec x0() const { return states.col(0); }
};

// Shooting from a guessed orbit point and period; the segment starts are
// taken along the guess trajectory and the anchor is (x0, f(x0)). A guess
// near k T converges to k traversals (period k T): find_attractor checks the
// minimal period (OrbitCharacter::traversals), shoot() does not.
ShootingResult shoot(const Model& m, ConstVecRef x0, double period, const ShootingOptions& o);
// From full multiple-shooting guesses (n x segments) and an explicit anchor
// (e.g. the previous orbit of a continuation).
ShootingResult shoot(const Model& m, const Mat& states, double period, ConstVecRef anchor_point,
                     ConstVecRef anchor_normal, const ShootingOptions& o);

}  // namespace stsp
