// `stsp continue`: a branch of equilibria (or of periodic orbits) followed in
// one named parameter, with its special points marked in the `type` column.
#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <iostream>
#include <numbers>

#include "cli_common.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/continuation.hpp"

namespace stsp::cli {

namespace {

struct ContinueCliOptions {
  ModelOptions model;
  OutputOptions output;
  std::string parameter;
  double to = 0;
  std::string branch = "cycle";
  int intervals = 60, degree = 4;
  double max_period = 0;
  double mesh_tolerance = 1e-9;
  std::vector<double> at;
  std::string x0;
  double ds = 0, ds_max = 0;
  int max_points = 5000;
  bool special_only = false;
  bool full_period = false;
  int from_hopf = 0;        // start the cycle branch at this Hopf point (from 1)
  double hopf_to = NAN;     // ... of the equilibrium branch continued to this value
  int switch_at = 0;        // follow the branch crossing at this special point (from 1)
  int direction = 1;        // side of the switched branch
};

// The special point number k (from 1) among those of the given types.
template <class Point>
const Point& nth_special(const std::vector<Point>& special, int k,
                         std::initializer_list<const char*> types, const std::string& what) {
  int seen = 0;
  for (const auto& s : special)
    for (const char* t : types)
      if (s.type == t && ++seen == k) return s;
  throw NumericalError(fmt::format("{} {} is not on the branch (it has {})", what, k, seen));
}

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

void finish_cycle_branch(const ContinueCliOptions& o, const Model& m, const CycleBranch& br,
                         const report::Metadata& meta) {
  if (br.points.empty()) throw NumericalError(br.status);
  if (!br.failed)  // a failed branch never replaces a file
    write_records(o.output, o.output.output, report::cycle_branch_records(m, br, o.special_only),
                  meta);
  std::cerr << report::cycle_branch_summary(br);
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
}

void run_cycle_continue(const ContinueCliOptions& o, const Model& m, const ContinuationOptions& co,
                        const report::Metadata& meta) {
  const CycleContinuationOptions cc = cycle_options(o, co);
  CycleBranch br;
  if (o.from_hopf > 0) {
    ContinuationOptions eo = co;
    eo.target = o.hopf_to;
    eo.at.clear();
    const auto eq = continue_equilibrium(m, equilibrium_start(m, o.x0), eo);
    const auto& h = nth_special(eq.special, o.from_hopf, {"H"}, "Hopf point");
    std::cerr << fmt::format("starting from the Hopf point {} = {:.12g} (omega = {:.10g}, x{})\n",
                             o.parameter, h.point.p, h.omega, h.multiplicity);
    br = continue_cycle_from_hopf(m, h, cc);
  } else {
    // The start orbit: the attractor reached from --x0 or the default start.
    const Vec start = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
    const AttractorResult a = find_attractor(m, start, OrbitOptions{});
    if (a.kind != AttractorKind::Cycle)
      throw NumericalError(fmt::format("the start does not reach a periodic orbit ({}: {}); give "
                                       "another --x0 or use --branch equilibrium",
                                       attractor_kind_name(a.kind), a.message));
    std::cerr << fmt::format("starting from the cycle with period {:.10g} ({})\n", a.orbit.period,
                             a.character.symmetry);
    br = continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
  }
  if (o.switch_at > 0) {
    std::cerr << report::cycle_branch_summary(br);
    const auto& sp = nth_special(br.special, o.switch_at, {"PD", "BPC"}, "PD or BPC point");
    std::cerr << fmt::format("switching at the {} at {} = {:.12g}\n", sp.type, o.parameter,
                             sp.point.p);
    br = continue_cycle_from_special(m, sp, cc, o.direction);
  }
  finish_cycle_branch(o, m, br, meta);
}

void run_continue(const ContinueCliOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
  (void)m.parameter(o.parameter);  // unknown names fail before any work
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
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  const auto meta = metadata(inv, cases);
  if (o.branch == "cycle") return run_cycle_continue(o, m, co, meta);
  if (o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  auto br = continue_equilibrium(m, equilibrium_start(m, o.x0), co);
  if (o.switch_at > 0) {
    std::cerr << report::equilibrium_branch_summary(br);
    const auto& bp = nth_special(br.special, o.switch_at, {"BP"}, "branch point");
    std::cerr << fmt::format("switching at the BP at {} = {:.12g}\n", o.parameter, bp.point.p);
    br = continue_equilibrium_from_bp(m, bp, co, o.direction);
  }
  if (br.points.empty()) throw NumericalError(br.status);
  if (!br.failed)
    write_records(o.output, o.output.output,
                  report::equilibrium_branch_records(m, br, o.special_only), meta);
  std::cerr << report::equilibrium_branch_summary(br);
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
}

}  // namespace

void register_continue(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<ContinueCliOptions>();
  auto* sub = root.add_subcommand(
      "continue", "pseudo-arclength continuation of a branch in one parameter, with special points");
  opts->model.add_to(*sub, false);
  opts->output.add_to(*sub);
  sub->add_option("--param", opts->parameter, "parameter to continue in (e.g. z0, w0, umax)")
      ->required();
  sub->add_option("--to", opts->to, "final value of the parameter")->required();
  sub->add_option("--branch", opts->branch,
                  "cycle (the periodic orbit reached from --x0 or the default start) or "
                  "equilibrium")
      ->capture_default_str();
  sub->add_option("--intervals", opts->intervals, "collocation mesh intervals (cycle branch)")
      ->capture_default_str();
  sub->add_option("--degree", opts->degree, "Gauss points per mesh interval (cycle branch)")
      ->capture_default_str();
  sub->add_option("--mesh-tolerance", opts->mesh_tolerance,
                  "refine the cycle mesh where |mu_trivial - 1| exceeds this")
      ->capture_default_str();
  sub->add_option("--max-period", opts->max_period,
                  "end a cycle branch where its period reaches this (0: no limit)");
  sub->add_option("--at", opts->at, "parameter values at which to write a point (comma-separated)")
      ->delimiter(',');
  sub->add_option("--x0", opts->x0, "start state (default: found by the equilibrium search)");
  sub->add_option("--ds", opts->ds, "first arclength step (0: |to - from| / 200)");
  sub->add_option("--ds-max", opts->ds_max, "largest arclength step (0: |to - from| / 20)");
  sub->add_option("--max-points", opts->max_points, "largest number of branch points")
      ->capture_default_str();
  sub->add_flag("--special-only", opts->special_only, "write only end and special points");
  sub->add_option("--from-hopf", opts->from_hopf,
                  "start the cycle branch at Hopf point K (from 1) of the equilibrium branch from "
                  "--x0 (or the least unstable equilibrium) continued to --hopf-to");
  sub->add_option("--hopf-to", opts->hopf_to,
                  "with --from-hopf: the value the equilibrium branch is continued to");
  sub->add_option("--switch", opts->switch_at,
                  "follow instead the branch through special point K (from 1) of the branch: "
                  "BP of equilibria, PD (the doubled cycle) or BPC of cycles");
  sub->add_option("--direction", opts->direction, "side of the switched branch: 1 or -1")
      ->capture_default_str();
  sub->add_flag("--full-period", opts->full_period,
                "collocate the whole period even of an orbit with a spatio-temporal symmetry");
  sub->callback([opts, &inv] { run_continue(*opts, inv); });
}

}  // namespace stsp::cli
