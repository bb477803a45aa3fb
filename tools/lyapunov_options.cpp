#include "lyapunov_options.hpp"

namespace stsp::cli {

void add_lyapunov_options(CLI::App& sub, LyapunovCliOptions& o) {
  o.model.add_to(sub, true);
  // RKF78 by default (see LyapunovOptions): CVODE must restart its
  // multistep method at every re-orthonormalisation, which makes it several
  // times slower here.
  o.integrator.method = method_name(LyapunovOptions{}.integrator.method);
  o.integrator.add_to(sub);
  o.output.add_to(sub);
  auto& l = o.lyap;
  sub.add_option("--exponents", l.exponents, "number of leading exponents (0: all)")
      ->capture_default_str();
  sub.add_option("--transient", l.transient, "state transient discarded [s]")
      ->capture_default_str();
  sub.add_option("--align", l.align, "tangent-vector alignment time discarded [s]")
      ->capture_default_str();
  sub.add_option("--duration", l.duration, "averaging time [s]")->capture_default_str();
  sub.add_option("--interval", l.interval,
                 "re-orthonormalisation interval [s] (0: adaptive, see --max-contraction)")
      ->capture_default_str();
  sub.add_option("--max-interval", l.max_interval, "largest adaptive interval [s]")
      ->capture_default_str();
  sub.add_option("--max-contraction", l.max_contraction,
                 "adaptive interval: largest shrinking of a tangent vector relative to its "
                 "column between two QRs")
      ->capture_default_str();
  sub.add_option("--blocks", l.blocks, "blocks for the standard errors (>= 2)")
      ->capture_default_str();
  add_seed_option(sub, l.seed, "the random initial tangent vectors");
  sub.add_option("--zero-tolerance", l.zero_tolerance,
                 "exponents with |lambda| <= max(this, 3 s.e.) count as zero [1/s]")
      ->capture_default_str();
  sub.add_option("--error-control", o.error_control,
                 "what the step-size control watches: state (the tangent vectors ride on its "
                 "steps), state+tangents (each tangent entry to its own size) or "
                 "state+columns (each tangent entry to its column's size)")
      ->capture_default_str();
  sub.add_option("--tangent-tolerance", l.tangent_tolerance,
                 "with state+tangents or state+columns: the tangent vectors' tolerances as a "
                 "multiple of --rtol and --atol (>= 1; 0: 100 with state+columns, 50 with "
                 "state+tangents for rkf78 and 20 for dopri5, 1 for bdf and adams)")
      ->capture_default_str();
  sub.add_option("--x0", o.x0, "initial state, comma-separated (default: the model's)")
      ->check(non_empty());
  sub.add_option("--running", o.running,
                 "also write the running estimate (CSV: set, t, lambda...) to this file");
  sub.add_option("--running-every", o.running_every,
                 "spacing of the running estimate [s] (default: duration / 100)");
  sub.add_flag("--floquet", o.floquet,
               "cross-check: find the cycle by shooting from the same start and add its "
               "Floquet exponents ln|mu|/T and their differences from the spectrum");
  o.progress.add_to(sub);
}

}  // namespace stsp::cli
