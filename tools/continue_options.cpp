#include "continue_options.hpp"

#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp::cli {

CycleContinuationOptions cycle_options(const ContinueCliOptions& o, const ContinuationOptions& co) {
  CycleContinuationOptions cc;
  cc.base = co;
  cc.intervals = o.intervals;
  cc.degree = o.degree;
  if (o.max_period > 0) cc.max_period = o.max_period;
  cc.at = o.at;
  cc.mesh_tolerance = o.mesh_tolerance;
  cc.use_symmetry = !o.full_period;
  cc.max_intervals = std::max(cc.max_intervals, o.intervals);
  return cc;
}

ContinuationOptions continuation_options(const ContinueCliOptions& o, const Model& m) {
  ContinuationOptions co;
  co.parameter = o.parameter;
  co.target = o.to;
  co.ds = o.ds;
  co.ds_max = o.ds_max;
  co.max_points = o.max_points;
  co.at = o.at;
  co.validate();
  if (o.branch != "cycle" && o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  if (o.branch == "cycle") cycle_options(o, co).validate();
  if (o.from_hopf < 0) throw InputError(fmt::format("--from-hopf {} must be >= 1", o.from_hopf));
  if (o.from_hopf > 0 && o.branch != "cycle")
    throw InputError("--from-hopf starts a cycle branch: it needs --branch cycle");
  if (o.from_hopf > 0 && !std::isfinite(o.hopf_to))
    throw InputError("--from-hopf needs --hopf-to, the value the equilibrium branch is continued to");
  if (o.switch_at < 0) throw InputError(fmt::format("--switch {} must be >= 1", o.switch_at));
  if (o.direction != 1 && o.direction != -1)
    throw InputError(fmt::format("--direction {} must be 1 or -1", o.direction));
  // From a Hopf point the cycle branch starts at the point, not at the
  // model's value: the range to check is the equilibrium branch's.
  ContinuationOptions first = co;
  if (o.from_hopf > 0) first.target = o.hopf_to;
  first.check_range(m);
  return co;
}

void add_continue_options(CLI::App& sub, ContinueCliOptions& o) {
  o.model.add_to(sub, false);
  o.output.add_to(sub);
  o.progress.add_to(sub);
  sub.add_option("--param", o.parameter, "parameter to continue in (e.g. z0, w0, umax)")
      ->required();
  sub.add_option("--to", o.to, "final value of the parameter")->required();
  sub.add_option("--branch", o.branch,
                 "cycle (the periodic orbit reached from --x0 or the default start) or "
                 "equilibrium")
      ->capture_default_str();
  sub.add_option("--intervals", o.intervals, "collocation mesh intervals (cycle branch)")
      ->capture_default_str();
  sub.add_option("--degree", o.degree, "Gauss points per mesh interval (cycle branch)")
      ->capture_default_str();
  sub.add_option("--mesh-tolerance", o.mesh_tolerance,
                 "refine the cycle mesh where |mu_trivial - 1| exceeds this")
      ->capture_default_str();
  sub.add_option("--max-period", o.max_period,
                 "end a cycle branch where its period reaches this (0: no limit)");
  sub.add_option("--at", o.at, "parameter values at which to write a point (comma-separated)")
      ->delimiter(',');
  sub.add_option("--x0", o.x0, "start state (default: found by the equilibrium search)");
  sub.add_option("--ds", o.ds, "first arclength step (0: |to - from| / 200)");
  sub.add_option("--ds-max", o.ds_max, "largest arclength step (0: |to - from| / 20)");
  sub.add_option("--max-points", o.max_points, "largest number of branch points")
      ->capture_default_str();
  sub.add_flag("--special-only", o.special_only, "write only end and special points");
  sub.add_option("--from-hopf", o.from_hopf,
                 "start the cycle branch at Hopf point K (from 1) of the equilibrium branch from "
                 "--x0 (or the least unstable equilibrium) continued to --hopf-to");
  sub.add_option("--hopf-to", o.hopf_to,
                 "with --from-hopf: the value the equilibrium branch is continued to");
  sub.add_option("--switch", o.switch_at,
                 "follow instead the branch through special point K (from 1) of the branch: "
                 "BP of equilibria, PD (the doubled cycle) or BPC of cycles");
  sub.add_option("--direction", o.direction, "side of the switched branch: 1 or -1")
      ->capture_default_str();
  sub.add_flag("--full-period", o.full_period,
               "collocate the whole period even of an orbit with a spatio-temporal symmetry");
}

}  // namespace stsp::cli
