#pragma once
// Lyapunov spectra by the standard QR (Benettin) method: the state is evolved
// together with k tangent vectors under the variational equation V' = J V
// (analytic Jacobian); every re-orthonormalisation interval the tangent
// vectors are replaced by the Q of their QR factorisation and log |R_ii| is
// accumulated. The tangent vectors ride on the VariationalFlow, so either
// integrator family carries them: CVODES (BDF or Adams, tangent vectors as
// forward sensitivities) or Boost.Odeint (RKF78 or Dopri5 on the augmented
// system).
//
// Each result carries its own checks: block-average standard errors, the sum
// of the exponents against the time-averaged divergence (Liouville: they are
// equal when k = dim), and the exponent nearest zero (one exponent of a flow
// that does not settle on an equilibrium is exactly zero).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct LyapunovOptions {
  int exponents = 0;            // k leading exponents; 0 = all (k = dim)
  double transient = 100.0;     // [s] state alone, discarded
  double align = 20.0;          // [s] tangent vectors evolved, discarded
  double duration = 1000.0;     // [s] averaging time
  // Re-orthonormalisation interval [s]. 0: adaptive, so that no tangent
  // vector shrinks by more than `max_contraction` relative to the length of
  // its own column before the next QR. That ratio bounds how much of the
  // integrator's relative error reaches log R_ii: a fixed long interval loses
  // the strongly contracting exponents in cancellation.
  double interval = 0.0;
  double max_interval = 1.0;    // [s] upper bound of the adaptive interval
  double max_contraction = 1e3;
  int blocks = 20;              // block averages for the standard errors (>= 2)
  std::uint64_t seed = 1;       // initial tangent vectors: seeded random orthonormal
  // Record the running estimate every this many seconds (0: not recorded).
  double running_every = 0.0;
  // Exponents with |λ| <= max(zero_tolerance, 3 standard errors) count as 0
  // for the verdict and the Kaplan-Yorke dimension [1/s].
  double zero_tolerance = 0.01;
  // bdf, adams (CVODES), dopri5 or rkf78 (Boost.Odeint). RKF78 by default,
  // shooting's method: its 13 stages take longer steps than Dopri5's 6. At
  // C1 (1000 s, rtol 1e-8, the defaults below) it takes 55k steps where
  // Dopri5 takes 220k, in 0.6 times the time, with the Liouville residual
  // |sum - mean divergence| at 3.8e-6 (Dopri5: 4.3e-6) and the exponents
  // within 3.5e-6 of Dopri5's strict path.
  IntegratorOptions integrator{.method = Method::Rkf78};
  // What the step-size control watches: the state alone (the tangent
  // vectors ride on its steps, as in shooting), or the state, the tangent
  // vectors and the divergence integral, these at tangent_tolerance times
  // the integrator's tolerances (see VariationalFlowOptions). The tangent
  // vectors hold the strongly contracting directions the state, on its
  // attractor, does not show, so with Dopri5 they set the step size when
  // they are controlled as strictly as the state. C1, 1000 s, rtol 1e-8
  // (steps; Liouville residual |sum - mean divergence| at C1 and Lorenz):
  //   factor 1: 382k, 1.9e-7, 1.1e-7     factor 20: 220k, 4.3e-6, 8.2e-7
  //   factor 10: 248k, 2.1e-6, 6.5e-7    factor 100: 172k, 2.0e-5, 1.2e-6
  //   state alone: 117k, 1.8e-4, 1.4e-6 (and C1's -29.5 moves by 1.8e-4)
  // The exponent that moves most moves by about the residual. 20 keeps it
  // below 1e-5 at C1 and 1e-6 at Lorenz. CVODES gains nothing from looser
  // tangents (its cost is the restart at every interval) and they move
  // C1's -29.5 by 4e-4.
  // With state+columns each tangent entry's tolerance scales with the
  // largest entry of its column: what log R_ii needs is the column's
  // relative accuracy, and entries near zero no longer hold the step to the
  // absolute tolerance. C1, 1000 s (steps; Liouville residual; largest
  // exponent deviation from the state+tangents path at 20, the default):
  //   columns, factor 10: 193k, 7.1e-6    factor 15: 179k, 9.4e-6
  //   factor 20: 173k, 1.2e-5, 7.4e-6     factor 100: 142k, 4.1e-5, 3.5e-5
  // (chaos-U4 at 100: 150k -> 101k steps, 1.6e-5). The exponent that moves
  // is the most contracting one. Lorenz gains little (169k -> 167k at 20).
  // RKF78 with state+tangents (C1 as above; Lorenz):
  //   factor 1: 81k, 8.6e-8, 9.1e-8     factor 20: 60k, 1.5e-6, 4.5e-7
  //   factor 50: 55k, 3.8e-6, 5.3e-7    factor 100: 51k, 6.8e-6, 5.5e-7
  // At 50 no preset's residual is more than 1.2 times Dopri5's at 20 (all
  // between 1.2e-6 and 3.8e-6), for a quarter of the steps.
  // 0: 100 with state+columns, 50 with state+tangents and RKF78, 20 with
  // state+tangents and Dopri5, 1 with CVODES.
  ErrorControl error_control = ErrorControl::StateAndTangents;
  double tangent_tolerance = 0.0;
  // Called with the fraction done (0..1) about a hundred times per run.
  std::function<void(double)> progress;

  void validate() const;  // throws InputError naming the bad option
};

struct LyapunovRunningPoint {
  double t = 0;                    // averaging time elapsed [s]
  std::vector<double> exponents;   // estimate over [0, t]
};

struct LyapunovResult {
  // In Gram-Schmidt order, which is descending once the tangent vectors have
  // converged; derived numbers use a sorted copy.
  std::vector<double> exponents;
  std::vector<double> standard_errors;  // from block averages
  double sum = 0;                       // Σ exponents
  double mean_divergence = 0;           // time average of tr J along the trajectory
  bool full_spectrum = false;           // k == dim: sum must equal mean_divergence
  int nearest_zero = -1;                // index of the exponent nearest 0
  double kaplan_yorke = 0;              // with the zero-classified exponents set to 0
  int positive = 0, zero = 0;           // counts under the zero threshold
  std::string verdict;                  // equilibrium, limit cycle, torus, chaos
  std::string verdict_rule;             // the threshold used, in words
  double duration = 0;                  // averaging time [s]
  long intervals = 0;                   // re-orthonormalisations while averaging
  double mean_interval = 0;             // [s]
  IntegratorStats stats;                // of the whole run
  Vec final_state;
  std::vector<LyapunovRunningPoint> running;
};

// Throws InputError for bad options, NumericalError when an integrator fails.
LyapunovResult lyapunov_spectrum(const Model& m, ConstVecRef x0, const LyapunovOptions& opts);

// Derived numbers, exposed for tests and other analyses. `exponents` sorted
// in descending order; `zero_band[i]` the half-width within which exponent i
// counts as zero.
double kaplan_yorke_dimension(const std::vector<double>& exponents);
struct SpectrumVerdict {
  int positive = 0, zero = 0;
  std::string verdict, rule;
};
SpectrumVerdict classify_spectrum(const std::vector<double>& exponents,
                                  const std::vector<double>& zero_band, bool full_spectrum,
                                  int dim);

// Seeded orthonormal dim x k matrix: the QR factor of normal variates from
// stream {} of seed (stsp/core/random.hpp, the same on every platform).
Mat random_orthonormal(int dim, int k, std::uint64_t seed);

}  // namespace stsp
