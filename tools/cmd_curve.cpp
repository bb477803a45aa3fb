// `stsp curve`: a codimension-one bifurcation point (Hopf or fold of
// equilibria) of a one-parameter branch, followed in a second parameter,
// with the codimension-two points on the curve marked in the `type` column.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/continuation.hpp"
#include "stsp/report/curve.hpp"

namespace stsp::cli {

namespace {

struct CurveCliOptions {
  ModelOptions model;
  OutputOptions output;
  std::string type, start, vary, branch = "equilibrium", x0;
  double to = 0, start_to = 0, ds = 0, ds_max = 0;
  int index = 1, max_points = 2000;
  std::vector<double> at;
  bool special_only = false;
};

void run_curve(const CurveCliOptions& o, const Invocation& inv) {
  if (o.type == "LPC" || o.type == "PD" || o.type == "NS" || o.branch == "cycle")
    throw InputError(fmt::format("curves of cycle points (LPC, PD, NS) are not available: --type "
                                 "must be H or LP on --branch equilibrium (got --type {}, --branch {})",
                                 o.type, o.branch));
  if (o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: equilibrium, cycle", o.branch));
  if (o.index < 1) throw InputError(fmt::format("--index {} must be >= 1", o.index));
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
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
  {
    auto at_target = m.clone();
    if (m.parameter(o.vary) == o.to)
      throw InputError(fmt::format("--to {} equals the start value of {}", o.to, o.vary));
    at_target->set_parameter(o.vary, o.to);  // an invalid value throws, naming it
  }
  ContinuationOptions bo;
  bo.parameter = o.start;
  bo.target = o.start_to;
  bo.validate();
  bo.check_range(m);
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  const auto meta = metadata(inv, cases);

  const auto br = continue_equilibrium(m, equilibrium_start(m, o.x0), bo);
  int seen = 0;
  const SpecialPoint* sp = nullptr;
  for (const auto& s : br.special)
    if (s.type == o.type && ++seen == o.index) sp = &s;
  if (!sp) {
    std::cerr << report::equilibrium_branch_summary(br);
    throw NumericalError(fmt::format("{} point {} is not on the {} branch to {} = {} (it has {})",
                                     o.type, o.index, o.start, o.start, o.start_to, seen));
  }
  std::cerr << fmt::format("starting from the {} at {} = {:.12g}{}\n", o.type, o.start, sp->point.p,
                           o.type == "H" ? fmt::format(" (omega = {:.10g}, x{})", sp->omega,
                                                       sp->multiplicity)
                                         : "");
  const auto cv = continue_curve(m, *sp, co);
  if (cv.points.empty()) throw NumericalError(cv.status);
  if (!cv.failed)  // a failed curve never replaces a file
    write_records(o.output, o.output.output, report::curve_records(m, cv, o.special_only), meta);
  std::cerr << report::curve_summary(cv);
  if (cv.failed) throw NumericalError("curve incomplete: " + cv.status);
}

}  // namespace

void register_curve(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<CurveCliOptions>();
  auto* sub = root.add_subcommand(
      "curve", "a Hopf or fold point of an equilibrium branch continued in a second parameter");
  opts->model.add_to(*sub, false);
  opts->output.add_to(*sub);
  sub->add_option("--type", opts->type, "H (Hopf) or LP (fold of equilibria)")->required();
  sub->add_option("--start", opts->start, "the parameter of the one-parameter branch (e.g. z0)")
      ->required();
  sub->add_option("--start-to", opts->start_to,
                  "the value the one-parameter branch is continued to")
      ->capture_default_str();
  sub->add_option("--vary", opts->vary, "the second parameter, followed along the curve")
      ->required();
  sub->add_option("--to", opts->to, "final value of the second parameter")->required();
  sub->add_option("--branch", opts->branch, "equilibrium (cycle curves are not available)")
      ->capture_default_str();
  sub->add_option("--index", opts->index, "follow the K-th point of the type on the branch")
      ->capture_default_str();
  sub->add_option("--x0", opts->x0, "start state of the branch (default: the equilibrium search's)");
  sub->add_option("--at", opts->at, "values of the second parameter at which to write a point")
      ->delimiter(',');
  sub->add_option("--ds", opts->ds, "first arclength step (0: |to - from| / 200)");
  sub->add_option("--ds-max", opts->ds_max, "largest arclength step (0: |to - from| / 20)");
  sub->add_option("--max-points", opts->max_points, "largest number of curve points")
      ->capture_default_str();
  sub->add_flag("--special-only", opts->special_only, "write only end and codimension-two points");
  sub->callback([opts, &inv] { run_curve(*opts, inv); });
}

}  // namespace stsp::cli
