#pragma once
// Periodic orbits of autonomous models: a transient run that detects the
// oscillation on a Poincaré section, single / multiple shooting solved with
// Ceres on the analytic shooting Jacobian (CVODES forward sensitivities, or
// the variational equations with Dopri5), Floquet analysis of the monodromy,
// the character and symmetry of the cycle, and a census of attractors from
// many starts.
//
// Typical use:
//   AttractorResult a = find_attractor(model, start, OrbitOptions{});
//   if (a.kind == AttractorKind::Cycle) { a.orbit.period; a.floquet.exponents; }
// Continuation: ShootingProblem gives the residual, its Jacobian and its
// derivative with respect to a named parameter; shoot() solves from a guess.
#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stsp/integrator.hpp"
#include "stsp/model.hpp"

namespace stsp {

// ---------------------------------------------------------------- flow map

// φ(x0, τ) of an autonomous model with dφ/dx0 and, when a parameter is named,
// dφ/dp. Bdf / Adams use CVODES forward sensitivities (error-controlled);
// Dopri5 integrates the variational equations with Boost.Odeint, the step
// size controlled by the state alone. Rosenbrock4 is not offered (it would
// need the Hessian).
class FlowMap {
 public:
  FlowMap(const Model& m, const IntegratorOptions& opts, std::string parameter = "");
  ~FlowMap();
  FlowMap(const FlowMap&) = delete;
  FlowMap& operator=(const FlowMap&) = delete;

  // out = φ(x0, tau); dx0 (n x n) and dp (n) are filled when non-null; dp
  // needs the parameter named at construction. factors, when non-null,
  // receives dx0 as a product F_K ... F_1 (F_1 first in the vector) of
  // propagators over short stretches of the trajectory, each started from
  // the identity: each is well-conditioned, so directions contracted far
  // below the round-off of dx0 itself stay resolved (see periodic_eigenvalues).
  // Dopri5 cuts a factor every few steps at no extra integration cost; CVODES
  // restarts its sensitivities at fixed times. Throws NumericalError.
  void evaluate(ConstVecRef x0, double tau, VecRef out, Mat* dx0 = nullptr, Vec* dp = nullptr,
                std::vector<Mat>* factors = nullptr);
  const std::string& parameter() const { return parameter_; }
  const Model& model() const { return model_; }
  long steps() const { return steps_; }  // internal steps taken so far, all calls

  struct Backend;  // CVODES or Dopri5, defined in src/orbit_flow.cpp

 private:
  const Model& model_;
  std::string parameter_;
  std::unique_ptr<Backend> backend_;
  long steps_ = 0;
};

// ---------------------------------------------------------------- shooting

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
  // the FlowMap factors of all segments in order (their product, last
  // leftmost, is the monodromy). Throws NumericalError.
  void evaluate(ConstVecRef z, VecRef residual, Mat* jacobian = nullptr, Vec* dr_dp = nullptr,
                std::vector<Mat>* segment_jacobians = nullptr,
                std::vector<Mat>* monodromy_factors = nullptr);
  FlowMap& flow() { return flow_; }

 private:
  const Model& model_;
  int n_, m_;
  FlowMap flow_;
  Vec anchor_, normal_, end_, f_, dp_;
  Mat seg_;
};

// Product of the segment Jacobians, last segment leftmost: the monodromy
// matrix of the orbit through the first segment start.
Mat monodromy_from_segments(const std::vector<Mat>& segment_jacobians);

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
  // Dopri5 (variational equations) by default: on the STSP network one
  // period with CVODES sensitivities costs ~30x more. Bdf / Adams select
  // CVODES forward sensitivities; the tests check the two agree.
  static IntegratorOptions default_integrator() {
    IntegratorOptions o;
    o.method = Method::Dopri5;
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
  int iterations = 0;               // Ceres iterations
  int evaluations = 0;              // shooting-map evaluations (with or without Jacobian)
  long steps = 0;                   // integrator steps, all evaluations
  Mat monodromy;                    // n x n, at the final point
  // The monodromy as a product of well-conditioned factors (FlowMap), for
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

// ---------------------------------------------------------------- Floquet

enum class Stability { Stable, Unstable, Marginal };
std::string stability_name(Stability s);  // "stable", "unstable", "marginal"

// Eigenvalues of a product F_K ... F_1 without forming it: orthogonal
// iteration on the cyclic product (a periodic QR), so each eigenvalue is
// resolved relative to itself, not to the largest one. At convergence the
// change of basis over one pass, P = Q_start^T Q_end, is block diagonal
// (1 x 1 blocks for real multipliers, 2 x 2 rotations for complex pairs)
// and each block's eigenvalues are those of P_bb times the product of the
// factors' triangular blocks, accumulated in logarithms (no underflow).
struct PeriodicEigenvalues {
  Eigen::VectorXcd values;          // sorted by decreasing modulus (0 if it underflows)
  Vec log_modulus, argument;        // ln|lambda| (always finite) and arg lambda
  int factors = 0;                  // factors given
  int groups = 0;                   // after merging neighbours (each condition <~ 1e4)
  int passes = 0;                   // orthogonal-iteration passes over the period
  int max_block = 0;                // largest diagonal block of P: 1 or 2 when converged
  double residual = 0;              // largest |P_ij| below the diagonal outside the blocks
  bool converged = false;           // max_block <= 2
};
PeriodicEigenvalues periodic_eigenvalues(const std::vector<Mat>& factors, int max_passes = 60);

struct FloquetResult {
  Eigen::VectorXcd multipliers;     // sorted by decreasing modulus
  Vec modulus, argument, exponents; // |mu|, arg mu, ln|mu| / T, in the same order
  // "periodic QR" (multipliers from the factors) or "monodromy eigenvalues".
  std::string method;
  PeriodicEigenvalues periodic;     // with method "periodic QR"
  // The same multipliers from the eigenvalues of the formed monodromy, and
  // the largest |mu_periodic - mu_monodromy| over multipliers with |mu| >=
  // 1e-6: two methods agreeing where both resolve them (NaN without factors).
  Eigen::VectorXcd monodromy_multipliers;
  double method_agreement = NAN;
  int trivial = -1;                 // index of the trivial multiplier
  double trivial_distance = 0;      // |mu_trivial - 1|: the accuracy check
  double trivial_alignment = 0;     // |cos| of its eigenvector with f(x_0)
  double flow_invariance = 0;       // |M f(x0) - f(x0)| / |f(x0)|, another check
  int leading = -1;                 // largest nontrivial multiplier (-1 if dim 1)
  std::string leading_kind;         // "real positive", "real negative", "complex pair"
  Stability stability = Stability::Marginal;
};

// marginal_band: nontrivial multipliers with ||mu| - 1| below it are marginal.
// From the formed monodromy: multipliers below ~1e-16 |mu_max| are round-off.
FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period, const Mat& monodromy,
                               double marginal_band = 1e-6);
// From the factors (ShootingResult::monodromy_factors): every multiplier
// resolved, with the monodromy eigenvalues kept for comparison. When
// periodic.converged is false (a block larger than 2 x 2 remained, e.g. three
// multipliers of one modulus), that block's multipliers are only as good as
// the monodromy's.
FloquetResult floquet_analysis(const Model& m, ConstVecRef x0, double period,
                               const std::vector<Mat>& monodromy_factors,
                               double marginal_band = 1e-6);

// ---------------------------------------------------------------- equilibria

struct EquilibriumResult {
  bool converged = false;
  std::string message;
  Vec x;
  double residual = 0;              // |f(x)|_inf
  Eigen::VectorXcd eigenvalues;     // of the Jacobian, sorted by decreasing real part
  Stability stability = Stability::Marginal;
  std::string symmetry;             // permutations fixing x: "(2 3)", "synchronous S3", "none"
  int iterations = 0;
};

// Damped Newton on f(x) = 0 (newton_equilibrium of stsp/equilibria.hpp), its
// spectrum and symmetry.
EquilibriumResult refine_equilibrium(const Model& m, ConstVecRef guess, double tolerance = 1e-10,
                                     int max_iterations = 50);

// ---------------------------------------------------------------- transient

struct TransientOptions {
  IntegratorOptions integrator = default_integrator();
  double settle = 5.0;              // run before the section is chosen [model time]
  double t_max = 2000.0;            // give up after this much model time
  // A return to the section matches an earlier one when every component
  // differs by at most tolerance * (1 + |x_j|).
  double return_tolerance = 1e-6;
  int max_multiplicity = 6;         // period-k returns looked for, k <= this
  // The trajectory counts as at rest when |f|_inf <= this * (1 + |x|_inf).
  double rest_speed = 1e-8;
  static IntegratorOptions default_integrator() {
    IntegratorOptions o;
    o.method = Method::Dopri5;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    return o;
  }
  void validate() const;
};

enum class TransientKind { Cycle, Equilibrium, Unresolved };
std::string transient_kind_name(TransientKind k);  // "cycle", "equilibrium", "unresolved"

struct TransientResult {
  TransientKind kind = TransientKind::Unresolved;
  std::string message;
  Vec x;                            // on the section (cycle); final state otherwise
  double period = 0;                // return time of the cycle
  int returns = 0;                  // section crossings per period (k of period-k)
  int section_component = -1;       // section: x[component] = level, rising
  double section_level = 0;
  double return_distance = 0;       // scaled distance of the matching returns
  double time = 0;                  // model time integrated
  long steps = 0;
};

TransientResult detect_oscillation(const Model& m, ConstVecRef start, const TransientOptions& o);

// ---------------------------------------------------------------- character

struct SymmetryElement {
  std::vector<int> permutation;     // unit i maps to permutation[i]
  int shift = 0, order = 1;         // time shift shift/order * T
  double deviation = 0;             // max scaled |x_{σ(i)}(t) - x_i(t + τ)|
  std::string label() const;        // "(1 2 3)+T/3", "(2 3)"
};

struct OrbitCharacter {
  double period = 0;
  std::vector<std::string> names;   // the variables described below
  Vec mean, amplitude;              // amplitude = (max - min) / 2 over one period
  Vec peak_phase;                   // phase in [0, 1) of each maximum, from x_0
  std::vector<int> peak_order;      // units by time of their maximum, from unit 0's
  std::vector<SymmetryElement> symmetries;  // surviving non-identity elements
  bool rotating_wave = false;       // an N-cycle with shift T/N survives (N = units)
  double rotating_wave_deviation = 0;  // smallest deviation among N-cycles at k T/N
  std::string symmetry;             // summary: "rotating wave Z3", "(2 3)", "none", "n/a"
  // k > 1 when the sampled "period" is k traversals of a cycle of period T/k
  // (x(T/k) = x(0) within the symmetry tolerance; k <= 12 on the grid).
  int traversals = 1;
  Trajectory samples;               // one period, samples + 1 points, t from 0 to T
};

// Samples one period from x0 (samples must be a multiple of 12 so every
// shift k T/N of N <= 4 units falls on the grid) and classifies it. Units are
// the model's units(); a model without units describes every variable and has
// symmetry "n/a". symmetry_tolerance bounds the scaled deviation.
OrbitCharacter characterise_orbit(const Model& m, ConstVecRef x0, double period,
                                  const IntegratorOptions& opts, int samples = 1200,
                                  double symmetry_tolerance = 1e-5);

// ---------------------------------------------------------------- attractors

struct OrbitOptions {
  TransientOptions transient;
  ShootingOptions shooting;
  int samples = 1200;               // per period, for the character
  double symmetry_tolerance = 1e-5;
  double equilibrium_tolerance = 1e-10;
  void validate() const;
};

enum class AttractorKind { Cycle, Equilibrium, Unresolved, Failed };
std::string attractor_kind_name(AttractorKind k);  // "cycle", "equilibrium", "unresolved", "failed"

struct AttractorResult {
  AttractorKind kind = AttractorKind::Failed;
  std::string message;              // why it failed / is unresolved; "ok" otherwise
  TransientResult transient;
  ShootingResult orbit;             // Cycle
  FloquetResult floquet;            // Cycle
  OrbitCharacter character;         // Cycle
  EquilibriumResult equilibrium;    // Equilibrium
};

// Transient, then shooting + Floquet + character for a cycle, or Newton +
// eigenvalues for an equilibrium. Never throws NumericalError: a failure is
// kind Failed with the reason (InputError still propagates).
AttractorResult find_attractor(const Model& m, ConstVecRef start, const OrbitOptions& o);

// K starts drawn from seed with a fixed generator (the same on every
// platform). STSP network: x uniform in its absorbing interval
// [-(N-1) z0 U_max / Γ, w0 / Γ], u in [1, U_max], φ in [0, 1]. Other models:
// each variable uniform in x_default ± max(1, |x_default|).
std::vector<Vec> random_initial_states(const Model& m, int count, std::uint64_t seed);

// Same cycle or equilibrium up to the model's permutation symmetry.
bool same_attractor(const Model& m, const AttractorResult& a, const AttractorResult& b,
                    double tolerance = 1e-4);

struct AttractorClass {
  AttractorResult representative;   // the first start that reached it
  std::vector<int> starts;          // indices of the starts that reached it
};

// Distinct attractors reached from the starts, in order of first appearance;
// unresolved and failed runs form classes of their own kind (one per reason
// for failures).
std::vector<AttractorClass> attractor_census(const Model& m, const std::vector<Vec>& starts,
                                             const OrbitOptions& o);

}  // namespace stsp
