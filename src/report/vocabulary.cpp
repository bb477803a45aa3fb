#include "stsp/report/vocabulary.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace stsp::report {

namespace {

// A robot scan in both directions writes some columns once per sweep, with
// the suffix _up (increasing z0) or _down; they follow the originals.
std::vector<ColumnInfo> with_sweeps(std::vector<ColumnInfo> v) {
  const char* per_sweep[] = {"status",         "start_from",    "mode",     "weight_symmetry",
                             "mode_period_s",  "mean_speed_m_s", "msd_exponent", "lyap_max",
                             "lyap_max_se"};
  for (const char* name : per_sweep) {
    const auto it = std::find_if(v.begin(), v.end(), [&](const ColumnInfo& c) { return c.name == name; });
    const ColumnInfo base = *it;  // every name above is in the vocabulary
    std::vector<ColumnInfo> both;
    for (const char* dir : {"up", "down"})
      both.push_back({base.name + "_" + dir, base.unit,
                      fmt::format("{}, of the {} sweep", base.meaning,
                                  std::string(dir) == "up" ? "upward (increasing z0)" : "downward"),
                      "robot-scan --direction both"});
    v.insert(std::find_if(v.begin(), v.end(), [&](const ColumnInfo& c) { return c.name == name; }) + 1,
             both.begin(), both.end());
  }
  return v;
}

}  // namespace

// Grouped by what they describe; within a group, in the order commands write
// them. Units: SI; "1" a pure number; "" text or a label.
const std::vector<ColumnInfo>& vocabulary() {
  static const std::vector<ColumnInfo> v = with_sweeps({
      // What a row is about.
      {"set", "", "parameter set: a preset name, 'custom', or the model's name", "all"},
      {"index", "1", "row index: grid point, branch point or special point, from 0",
       "continue, scan"},
      {"attractor", "1", "number of the distinct attractor within its set, from 0", "orbit"},
      {"starts", "", "starts that reached this attractor / starts tried", "orbit"},
      {"robot", "1", "robot number within its world, from 1", "robot"},
      {"system", "", "isolated network, robot in air or robot on the ground", "robot --compare"},
      {"{parameter}", "", "value of a model parameter (w0, z0, umax, mu, ...)",
       "analyse, continue, curve, scan, robot"},
      {"paper_mode", "", "the paper's mode name for the robot on the ground at this preset",
       "analyse, robot"},
      {"t", "s", "time", "simulate, orbit --orbit-file, lyapunov --running"},
      {"{state}", "", "a state variable (x_i, u_i, phi_i for the network)",
       "simulate, equilibria, continue, curve, orbit --orbit-file, robot --series"},
      {"{observable}", "", "a quantity derived from the state (y_i firing rate, xt_i target [m])",
       "simulate, robot --series"},
      // Outcome.
      {"kind", "", "what the run reached: cycle, equilibrium, torus, chaos, unresolved, failed",
       "analyse, orbit, scan"},
      {"status", "", "'ok', or why the row has no result", "all tables of results"},
      {"type", "",
       "special point of a branch: H, LP, BP, LPC, BPC, PD, NS; of a curve: BT, CP, ZH, GH, HH; "
       "UZ a requested value; EP end point",
       "continue, curve"},
      {"source", "", "how a scan point was reached: transient, continued, kicked, ...", "scan"},
      {"stability", "", "stable, unstable or marginal, from eigenvalues or Floquet multipliers",
       "analyse, orbit, equilibria, continue, curve, scan"},
      {"unstable", "1",
       "eigenvalues with positive real part (equilibrium) or multipliers outside the unit "
       "circle (cycle)",
       "equilibria, continue, curve"},
      // Periodic orbits.
      {"period_s", "s", "period of the cycle, from shooting", "analyse, orbit, continue, curve, scan, lyapunov --floquet, robot --compare"},
      {"residual", "1",
       "norm of the final residual (shooting: 2-norm; Newton: max-norm of f; curve: of the "
       "extended system)",
       "orbit, equilibria, continue, curve"},
      {"tolerance", "1",
       "the bound a check was compared with (orbit: the residual; continue and curve: a special "
       "point's distance)",
       "orbit, continue, curve"},
      {"iterations", "1",
       "Ceres (Levenberg-Marquardt) iterations of the shooting solve (matrix-free: Newton steps)",
       "orbit"},
      {"termination", "", "Ceres' termination type (matrix-free: CONVERGENCE or NO_CONVERGENCE)",
       "orbit"},
      {"segments", "1", "shooting segments (1: single shooting)", "orbit"},
      {"returns", "1", "section crossings per period found by the transient (period-k: k)",
       "orbit"},
      {"mu_trivial_err", "1",
       "|mu_trivial - 1|: the accuracy check of the Floquet multipliers (LPC curve: of the mean "
       "of the two multipliers nearest 1)",
       "analyse, orbit, continue, curve, scan, robot --compare"},
      {"test_g", "1",
       "the bordered test function of a cycle curve, 0 where the LPC, PD or NS condition holds "
       "(NS: the larger of its two entries)",
       "curve"},
      {"mu_trivial_align", "1",
       "|cos| of the angle between the trivial multiplier's eigenvector and f(x0)", "orbit"},
      {"mu_agreement", "1",
       "largest |mu| difference between the periodic QR and the monodromy's eigenvalues, over "
       "|mu| >= 1e-6",
       "orbit"},
      {"qr_max_block", "1", "largest diagonal block left by the periodic QR (<= 2: converged)",
       "orbit"},
      {"shooting", "",
       "'matrix-free' (Newton-GMRES, Arnoldi) on rows of that path; absent on dense rows",
       "orbit"},
      {"products", "1",
       "monodromy-vector products of the Newton-GMRES solves (one integration with one tangent "
       "each)",
       "orbit"},
      {"mu_ritz_residual", "1",
       "largest |M y - mu y| (|y| = 1) of the leading multipliers' Arnoldi pairs",
       "orbit"},
      {"mu_lead_abs", "1", "modulus of the leading nontrivial Floquet multiplier",
       "analyse, orbit, continue, scan"},
      {"mu_lead_arg", "rad", "argument of the leading nontrivial Floquet multiplier",
       "orbit, continue, scan"},
      {"mu_lead_kind", "", "real positive, real negative or complex pair", "orbit, scan"},
      {"mu_second_abs", "1", "modulus of the second nontrivial Floquet multiplier", "continue"},
      {"mu_second_arg", "rad", "argument of the second nontrivial Floquet multiplier", "continue"},
      {"mu{k}_abs", "1",
       "modulus of Floquet multiplier k (by decreasing modulus; --shooting matrix-free: the "
       "--leading K only)",
       "orbit --multipliers"},
      {"mu{k}_arg", "rad", "argument of Floquet multiplier k", "orbit --multipliers"},
      {"floquet{k}", "1/s", "Floquet exponent ln|mu_k| / T", "orbit --multipliers, lyapunov --floquet"},
      {"amplitude", "", "largest (max - min) / 2 over one period of a unit's first variable",
       "continue, scan"},
      {"symmetry", "",
       "permutation symmetry kept: 'rotating wave Z3', '(2 3)', '(1 2)+T/2', 'none'",
       "analyse, orbit, scan"},
      {"rotating_wave_dev", "1", "smallest scaled deviation from a rotating wave", "orbit"},
      {"peak_order", "", "units in the order of their maxima within a period, e.g. 1-3-2",
       "analyse, orbit, scan"},
      {"{state}_mean", "", "mean of a state variable over one period", "orbit"},
      {"{state}_amp", "", "half peak-to-peak amplitude of a state variable over one period",
       "orbit"},
      // Equilibria.
      {"eig_lead_re", "1/s", "real part of the equilibrium's leading eigenvalue",
       "orbit, continue, scan"},
      {"eig_lead_im", "1/s", "imaginary part of the equilibrium's leading eigenvalue",
       "orbit, continue"},
      {"eig{k}_re", "1/s", "real part of eigenvalue k (by decreasing real part)", "equilibria"},
      {"eig{k}_im", "1/s", "imaginary part of eigenvalue k", "equilibria"},
      {"hopf_omega", "rad/s", "angular frequency of the critical pair at a Hopf point",
       "continue, curve"},
      {"h_kind", "",
       "on a Hopf curve: hopf, neutral_saddle where kappa <= 0 (real eigenvalues "
       "+-sqrt(-kappa), past a Bogdanov-Takens point), bogdanov_takens at the BT row",
       "curve"},
      {"ns_kind", "",
       "on an NS curve of cycles: ns, neutral_saddle where |ns_kappa| > 1 (real multipliers mu, "
       "1/mu, past a 1:2 resonance), R2 at that row",
       "curve"},
      {"ns_kappa", "1",
       "on an NS curve of cycles: the unknown kappa of (M^2 - 2 kappa M + I) v = 0, the cosine of "
       "the critical pair's angle; -1 at R2",
       "curve"},
      {"kappa", "1/s^2",
       "on a Hopf curve: the unknown kappa of (J^2 + kappa I) v = 0, omega^2 at a Hopf point, "
       "-mu^2 at a neutral saddle, 0 at Bogdanov-Takens",
       "curve"},
      {"critical_re", "1/s",
       "on a curve: Re of the critical pair (H) or the real eigenvalue closest to zero (LP), the "
       "defining condition's residual",
       "curve"},
      {"l1", "1",
       "first Lyapunov coefficient of a Hopf point (Kuznetsov's normalisation <p,q> = <q,q> = 1; "
       "< 0 supercritical)",
       "curve"},
      {"fold_a", "1", "quadratic normal-form coefficient a = <p, B(q,q)> / 2 of a fold (0: cusp)",
       "curve"},
      {"check", "", "what a codimension-two point's distance measures (lambda_2, l1, ...; cycle "
       "curves: mu + 1 or mu - 1 of the multiplier arriving at -1 or +1)",
       "curve"},
      {"check_distance", "1",
       "on a cycle curve, the absolute value of check at a codimension-two point (LPPD, R2): the "
       "arriving multiplier's distance from -1 or +1, from the mean of the multipliers there",
       "curve"},
      {"check_tolerance", "1", "the bound check_distance met (cycle curves)", "curve"},
      {"state_norm", "", "Euclidean norm of the state", "continue"},
      {"local_error", "1",
       "largest estimated local error of the collocation polynomials on the mesh (cycle branch)",
       "continue"},
      {"distance", "1",
       "a special point's distance from its condition: |mu - 1| (LPC), ||mu| - 1| (PD, NS, BPC), "
       "|Re lambda| of the equilibrium at a Hopf end; on a curve, |check| of a codimension-two "
       "point; on a cycle curve, |mu + 1| (PD), half the split of the two multipliers nearest "
       "1 (LPC), or max(|mu1 mu2 - 1|, |mu1 + mu2 - 2 kappa|) of the critical pair (NS, and "
       "neutral saddles past it)",
       "continue, curve"},
      {"eq_symmetry", "", "permutation pattern of an equilibrium: 3, 2+1, 1+1+1", "scan"},
      {"id", "1", "equilibrium number within its set", "equilibria"},
      {"class", "1", "symmetry class: equilibria with the same class are permutations of each other",
       "equilibria"},
      {"copies", "1", "distinct permuted copies of the equilibrium (-1: more than 2^63 - 1)", "equilibria"},
      {"pattern", "", "sizes of the groups of equal units: 3, 2+1, 1+1+1", "equilibria"},
      {"hits", "1", "seeds whose Newton iteration converged to this equilibrium", "equilibria"},
      {"attractors", "1", "distinct attractors found from the point's starts", "scan"},
      {"note", "",
       "why a scan point failed, why its neighbour's state was not kept, or the Lyapunov "
       "spectrum that classified it",
       "scan"},
      // Lyapunov spectra.
      {"lambda{k}", "1/s", "Lyapunov exponent k (Gram-Schmidt order, descending)",
       "analyse, lyapunov"},
      {"lambda{k}_se", "1/s", "standard error of Lyapunov exponent k, from block averages",
       "analyse, lyapunov"},
      {"lambda_sum", "1/s", "sum of the computed Lyapunov exponents", "lyapunov"},
      {"mean_divergence", "1/s", "time average of tr J along the trajectory", "lyapunov"},
      {"lambda_sum_minus_divergence", "1/s",
       "sum of all exponents minus the mean divergence (Liouville: 0)", "lyapunov"},
      {"lambda_nearest_zero", "1/s", "the exponent nearest zero", "lyapunov"},
      {"kaplan_yorke", "1", "Kaplan-Yorke dimension", "lyapunov"},
      {"verdict", "", "equilibrium, limit cycle, torus, chaos, from the Lyapunov spectrum",
       "analyse, lyapunov"},
      {"zero_tolerance", "1/s", "exponents within max(this, 3 SE) of 0 count as zero", "lyapunov"},
      {"intervals", "1", "re-orthonormalisations while averaging", "lyapunov"},
      {"mean_interval_s", "s", "mean re-orthonormalisation interval", "lyapunov"},
      {"steps", "1", "integrator steps of the whole run", "lyapunov"},
      {"floquet_status", "",
       "'cycle', or why there is no cycle to compare the spectrum with", "lyapunov --floquet"},
      {"lambda{k}_minus_floquet", "1/s", "Lyapunov exponent k minus Floquet exponent k",
       "lyapunov --floquet"},
      {"max_lambda_minus_floquet", "1/s", "largest |lambda_k - floquet_k|", "lyapunov --floquet"},
      // Simulation summaries.
      {"sim_period_s", "s", "mean time between upward mid-level crossings of a simulated run",
       "analyse, robot --compare"},
      {"period_jitter", "1", "standard deviation of the crossing intervals / their mean",
       "analyse, robot"},
      {"cycles", "1", "crossing intervals counted", "robot --compare"},
      {"x1_range", "", "max - min of x_1 over the analysed window", "analyse"},
      {"static_x1_range", "", "the same with static synapses (u phi = 1)", "analyse"},
      // The robot.
      {"paper_transport", "", "the paper's transport for its mode: bounded, ballistic, diffusive",
       "robot"},
      {"environment", "", "open, air, arena or maze", "robot"},
      {"actuator", "", "spring (the paper's damped spring) or servo (clipped PID)", "robot"},
      {"window_s", "s", "analysed time (after the transient)", "robot"},
      {"distance_m", "m", "path length of the centre in the ground plane", "robot"},
      {"mean_speed_m_s", "m/s", "distance / window", "robot"},
      {"displacement_m", "m", "distance between the first and last position of the window",
       "robot"},
      {"xmin", "m", "bounding box of the centre's track", "robot"},
      {"xmax", "m", "bounding box of the centre's track", "robot"},
      {"ymin", "m", "bounding box of the centre's track", "robot"},
      {"ymax", "m", "bounding box of the centre's track", "robot"},
      {"msd_tau_min_s", "s", "smallest lag of the MSD fit", "robot"},
      {"msd_tau_max_s", "s", "largest lag of the MSD fit", "robot"},
      {"msd_exponent", "1", "slope of log d^2(tau) against log tau (2 ballistic, 1 diffusive)",
       "robot"},
      {"msd_fit_rms", "1", "rms residual of the MSD fit in ln d^2", "robot"},
      {"transport", "", "bounded, diffusive, ballistic or at rest, from the MSD exponent",
       "robot"},
      {"weight_period_s", "s", "dominant period of the weights' positions (periodogram peak)",
       "robot"},
      {"weight_period_crossing_s", "s", "period of weight 1 from its mid-level crossings",
       "robot"},
      {"max_slider_error_m", "m", "largest offset of a weight from its rod (a constraint check)",
       "robot"},
      {"max_kinetic_energy_J", "J", "largest kinetic energy seen (a bound check)", "robot"},
      {"ode_messages", "1", "recoverable complaints of ODE's solver", "robot"},
      // The robot's embodied mode (docs/robot-modes.md has the rule).
      {"mode", "", "embodied mode: rest, circle, torus, snake, chaos or other", "robot, analyse"},
      {"weight_symmetry", "",
       "Z3 (three weights alike, shifted by thirds), 2+1 (exactly two alike) or none",
       "robot, analyse"},
      {"mode_period_s", "s", "period of a periodic embodied mode (network returns to the section)",
       "robot, analyse"},
      {"section_neuron", "1", "neuron whose x_i crossing its mid-range defines the section",
       "robot"},
      {"section_returns", "1", "upward crossings of the section in the analysed window", "robot"},
      {"return_spread", "1",
       "smallest median distance of returns k apart (k <= 6), in units of the orbit's size",
       "robot"},
      {"return_stretch", "1",
       "mean ln of how the return map stretches nearest returns (0 on an invariant curve)",
       "robot"},
      {"turn_per_period_rad", "rad", "heading turn of the rigid motion per mode period", "robot"},
      {"displacement_per_period_m", "m", "displacement of the rigid motion per mode period",
       "robot"},
      {"total_turn_rad", "rad", "|turn per period| times the periods in the window", "robot"},
      {"path_radius_m", "m", "mean distance of the path from the centre of the rigid motion",
       "robot"},
      {"path_inner", "1", "smallest distance of the path from that centre / the mean", "robot"},
      {"path_outer", "1", "largest distance of the path from that centre / the mean", "robot"},
      {"w{k}_mean_m", "m", "mean position of weight k (over whole periods if periodic)", "robot"},
      {"w{k}_amplitude_m", "m", "max - min of weight k's position", "robot"},
      {"w{k}_period_s", "s", "period of weight k from its mid-level crossings", "robot"},
      {"w{k}_uptime", "1", "fraction of the time weight k spends above its mean", "robot"},
      {"shift_12", "1", "best cyclic shift of weight 2 onto weight 1, in periods", "robot"},
      {"shift_23", "1", "best cyclic shift of weight 3 onto weight 2, in periods", "robot"},
      {"shift_13", "1", "best cyclic shift of weight 3 onto weight 1, in periods", "robot"},
      {"lyap_max", "1/s",
       "largest Lyapunov exponent of the closed loop (two copies of the world, Benettin)",
       "robot --lyapunov, analyse"},
      {"lyap_max_se", "1/s", "its standard error, from 10 block slopes",
       "robot --lyapunov, analyse"},
      {"lyap_reduction", "",
       "symmetries removed from the separation: plane+yaw, translation+yaw or none",
       "robot --lyapunov"},
      {"mode_period_ratio", "1", "embodied mode period / the isolated network's period",
       "analyse"},
      {"air_waveform_correlation", "1",
       "correlation of the air-suspended robot's x^t cycle with the isolated network's", "analyse"},
      {"air_period_ratio", "1", "air-suspended robot's x^t period / the isolated network's",
       "analyse"},
      {"embodied_modes", "", "distinct modes from the random starts: name, symmetry, period, count",
       "analyse --robot-starts"},
      {"robot_status", "", "'ok', or why the robot columns are empty", "analyse"},
      {"embodied_mode", "1", "number of the distinct embodied mode within its set, from 1",
       "robot --starts"},
      {"reached", "", "starts that reached this mode / starts tried", "robot --starts"},
      {"start", "1", "number of the first start that reached it, from 1", "robot --starts"},
      {"start_x0", "", "network start of the first start that reached it (for --x0)",
       "robot --starts"},
      {"start_heading_rad", "rad", "its heading (for --heading)", "robot --starts"},
      {"failed_starts", "1", "starts whose run failed", "robot --starts"},
      // Robot scans (adiabatic continuation along z0) and noise ramps.
      {"start_from", "",
       "where a robot-scan point's run started: 'default start', or 'index N', the grid point "
       "whose final state it continued",
       "robot-scan"},
      {"hysteresis", "",
       "yes when the upward and downward sweeps reach different modes at the point, no when "
       "the same, empty unless both completed",
       "robot-scan --direction both"},
      {"level", "1", "noise level number, from 0 (0: the starting run, before the ramp)",
       "robot --noise-ramp"},
      {"sigma", "1", "relative sensor noise sigma of the level", "robot --noise-ramp"},
      {"seed", "1", "seed of the sensor noise", "robot --noise-ramp"},
      {"same_as_start", "",
       "yes when the level's mode is the starting run's (name, symmetry, period within 1 %)",
       "robot --noise-ramp"},
      // The robot's time series.
      {"x", "m", "position of the robot's centre", "robot --series"},
      {"y", "m", "position of the robot's centre", "robot --series"},
      {"z", "m", "position of the robot's centre (height)", "robot --series"},
      {"qw", "1", "orientation of the shell, unit quaternion (w, x, y, z)", "robot --series"},
      {"qx", "1", "orientation of the shell, unit quaternion (w, x, y, z)", "robot --series"},
      {"qy", "1", "orientation of the shell, unit quaternion (w, x, y, z)", "robot --series"},
      {"qz", "1", "orientation of the shell, unit quaternion (w, x, y, z)", "robot --series"},
      {"vx", "m/s", "velocity of the shell", "robot --series"},
      {"vy", "m/s", "velocity of the shell", "robot --series"},
      {"vz", "m/s", "velocity of the shell", "robot --series"},
      {"wx", "1/s", "angular velocity of the shell", "robot --series"},
      {"wy", "1/s", "angular velocity of the shell", "robot --series"},
      {"wz", "1/s", "angular velocity of the shell", "robot --series"},
      {"xa{k}", "m", "position x^a_k of weight k along its rod", "robot --series"},
      {"period_ratio", "1", "crossing period / the isolated network's crossing period",
       "robot --compare"},
      {"xt1_amplitude_m", "m", "max - min of the target x^t_1", "robot --compare"},
      {"waveform_correlation", "1", "correlation of the x^t cycle with the isolated network's",
       "robot --compare"},
      {"best_shift_cycles", "1", "cyclic shift of that best match, in periods", "robot --compare"},
      {"waveform_rms_m", "m", "rms difference of the best-matched x^t cycles", "robot --compare"},
      // The vocabulary itself.
      {"column", "", "a column name or template", "columns"},
      {"unit", "", "its SI unit (1: a pure number; empty: text)", "columns"},
      {"meaning", "", "what it holds", "columns"},
      {"commands", "", "the subcommands that write it", "columns"},
  });
  return v;
}

const ColumnInfo* find_column(std::string_view name) {
  const auto& v = vocabulary();
  const auto it = std::find_if(v.begin(), v.end(), [&](const ColumnInfo& c) { return c.name == name; });
  return it == v.end() ? nullptr : &*it;
}

}  // namespace stsp::report
