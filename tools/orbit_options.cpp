#include "orbit_options.hpp"

namespace stsp::cli {

OrbitOptions orbit_options(const OrbitCliOptions& o) {
  OrbitOptions oo;
  oo.shooting.integrator = o.integrator.resolve();
  oo.shooting.segments = o.segments;
  oo.shooting.tolerance = o.tolerance;
  oo.shooting.max_iterations = o.max_iterations;
  oo.shooting.max_period_change = o.max_period_change;
  oo.transient.integrator.rtol = o.transient_rtol;
  oo.transient.integrator.atol = o.transient_rtol * 1e-2;
  oo.transient.t_max = o.t_max;
  oo.samples = o.samples;
  oo.path = parse_shooting_path(o.shooting);
  oo.krylov.leading = o.leading;
  oo.validate();
  return oo;
}

void add_orbit_options(CLI::App& sub, OrbitCliOptions& o) {
  o.model.add_to(sub, true);
  // Before add_to, which shows it as the default.
  o.integrator.method = "rkf78";
  o.integrator.add_to(sub, 1e-10, 1e-12);
  o.output.add_to(sub);
  o.progress.add_to(sub);
  sub.add_option("--x0", o.x0, "start state (default: the model's default start)")
      ->check(non_empty());
  sub.add_option("--starts", o.starts,
                 "K > 0: K seeded random starts; one row per distinct attractor (up to symmetry)")
      ->capture_default_str();
  add_seed_option(sub, o.seed, "the random starts");
  sub.add_option("--segments", o.segments, "shooting segments (1: single shooting)")
      ->capture_default_str();
  sub.add_option("--shooting", o.shooting,
                 "auto (matrix-free from 30 state components, i.e. N >= 10), dense (Ceres, all "
                 "multipliers) or matrix-free (Newton-GMRES, the --leading K multipliers)")
      ->capture_default_str();
  sub.add_option("--leading", o.leading,
                 "K: Floquet multipliers of the matrix-free path (Arnoldi), 1..state dimension")
      ->capture_default_str();
  sub.add_option("--tolerance", o.tolerance,
                 "converged when |residual|_2 <= tolerance * (1 + |x0|_inf)")
      ->capture_default_str();
  sub.add_option("--max-iterations", o.max_iterations, "Ceres iterations allowed")
      ->capture_default_str();
  sub.add_option("--max-period-change", o.max_period_change,
                 "fail when the period leaves [T/(1+f), T(1+f)] of the transient's guess T")
      ->capture_default_str();
  sub.add_option("--transient-rtol", o.transient_rtol,
                 "rtol of the Dopri5 transient's returns to its section, which give the "
                 "first guess (its first 10 s, settling and placing the section, at "
                 "max(this, 1e-6))")
      ->capture_default_str();
  sub.add_option("--t-max", o.t_max, "give up the transient after this model time [s]")
      ->capture_default_str();
  sub.add_option("--samples", o.samples, "samples per period (a multiple of 12)")
      ->capture_default_str();
  sub.add_flag("--multipliers", o.multipliers,
               "add |mu|, arg mu and ln|mu|/T of every Floquet multiplier");
  sub.add_option("--orbit-file", o.orbit_file,
                 "write each converged orbit, sampled over one period, as CSV to this file")
      ->check(non_empty());
}

}  // namespace stsp::cli
