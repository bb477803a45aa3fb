#include "curve_options.hpp"

#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp::cli {

std::string curve_branch(const CurveCliOptions& o) {
  const bool cycle_type = o.type == "LPC" || o.type == "PD" || o.type == "NS";
  const bool eq_type = o.type == "H" || o.type == "LP";
  if (!o.branch.empty() && o.branch != "equilibrium" && o.branch != "cycle")
    throw InputError(fmt::format("--branch '{}' is not one of: equilibrium, cycle", o.branch));
  if (!cycle_type && !eq_type)
    throw InputError(fmt::format(
        "--type '{}' is not one of: H, LP (equilibrium), LPC, PD, NS (cycle)", o.type));
  if (o.switch_at < 0)
    throw InputError(fmt::format("--switch {} must be >= 1 (0: no switch)", o.switch_at));
  if (o.direction != 1 && o.direction != -1)
    throw InputError(fmt::format("--direction {} is not 1 or -1", o.direction));
  const std::string branch = o.branch.empty() ? (cycle_type ? "cycle" : "equilibrium") : o.branch;
  if (cycle_type && branch == "equilibrium")
    throw InputError(fmt::format("--type {} is a point of cycles: it needs --branch cycle, not "
                                 "--branch equilibrium",
                                 o.type));
  if (o.switch_at > 0 && branch != "cycle")
    throw InputError("--switch switches cycle branches: it needs --type LPC, PD or NS");
  if (eq_type && branch == "cycle")
    throw InputError(fmt::format("--type {} is a point of equilibria: it needs --branch "
                                 "equilibrium, not --branch cycle",
                                 o.type));
  return branch;
}

CurveOptions curve_options(const CurveCliOptions& o, const Model& m) {
  if (o.index < 1) throw InputError(fmt::format("--index {} must be >= 1", o.index));
  CurveOptions co;
  co.type = o.type;
  co.parameter = o.start;
  co.vary = o.vary;
  co.target = o.to;
  co.ds = o.ds;
  co.ds_max = o.ds_max;
  co.max_points = o.max_points;
  co.at = o.at;
  co.validate();
  (void)m.parameter(o.start);
  auto at_target = m.clone();
  if (m.parameter(o.vary) == o.to)
    throw InputError(fmt::format("--to {} equals the start value of {}", o.to, o.vary));
  at_target->set_parameter(o.vary, o.to);  // an invalid value throws, naming it
  return co;
}

ContinuationOptions start_branch_options(const CurveCliOptions& o, const Model& m) {
  ContinuationOptions bo;
  bo.parameter = o.start;
  bo.target = o.start_to;
  bo.validate();
  bo.check_range(m);
  return bo;
}

void add_curve_options(CLI::App& sub, CurveCliOptions& o) {
  o.model.add_to(sub, false);
  o.output.add_to(sub);
  o.progress.add_to(sub);
  sub.add_option("--type", o.type,
                 "H (Hopf) or LP (fold) of equilibria; LPC (fold), PD (period doubling) or NS "
                 "(Neimark-Sacker) of cycles")
      ->required();
  sub.add_option("--start", o.start, "the parameter of the one-parameter branch (e.g. z0)")
      ->required();
  sub.add_option("--start-to", o.start_to, "the value the one-parameter branch is continued to")
      ->capture_default_str();
  sub.add_option("--vary", o.vary, "the second parameter, followed along the curve")->required();
  sub.add_option("--to", o.to, "final value of the second parameter")->required();
  sub.add_option("--branch", o.branch,
                 "equilibrium or cycle (the periodic orbit reached from --x0 or the default "
                 "start); default: the one --type belongs to");
  sub.add_option("--switch", o.switch_at,
                 "cycle: switch at the K-th PD or BPC of the branch first (the period-doubled or "
                 "crossing branch carries the point)");
  sub.add_option("--direction", o.direction, "with --switch: side of the switched branch, 1 or -1")
      ->capture_default_str();
  sub.add_option("--index", o.index, "follow the K-th point of the type on the branch")
      ->capture_default_str();
  sub.add_option("--x0", o.x0,
                 "start state of the branch (default: the equilibrium search's; cycle: the "
                 "model's default start, run onto its attractor)");
  sub.add_option("--at", o.at, "values of the second parameter at which to write a point")
      ->delimiter(',');
  sub.add_option("--ds", o.ds, "first arclength step (0: the default of the curve)");
  sub.add_option("--ds-max", o.ds_max, "largest arclength step (0: the default of the curve)");
  sub.add_option("--max-points", o.max_points, "largest number of curve points")
      ->capture_default_str();
  sub.add_flag("--special-only", o.special_only, "write only end and codimension-two points");
}

}  // namespace stsp::cli
