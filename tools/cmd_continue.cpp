// `stsp continue`: a branch of equilibria (or of periodic orbits) followed in
// one named parameter, with its special points marked in the `type` column.
#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/equilibria/search.hpp"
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
  int segments = 1;
  std::string x0;
  double ds = 0, ds_max = 0;
  int max_points = 5000;
  bool special_only = false;
};

// Start of an equilibrium branch: the given state, else the least unstable
// equilibrium the seeded search finds (ties: the first class).
Vec equilibrium_start(const Model& m, const std::string& x0) {
  if (!x0.empty()) return parse_state(x0, m, "--x0");
  const auto res = find_equilibria(m, equilibrium_seeds(m, 200, 1));
  if (res.equilibria.empty())
    throw NumericalError("no equilibrium found from 200 seeds; give a start with --x0");
  const FoundEquilibrium* best = &res.equilibria.front();
  for (const auto& e : res.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  std::cerr << fmt::format("starting from equilibrium class {} ({}, {} unstable eigenvalues)\n",
                           best->symmetry_class, stability_name(best->spectrum.stability),
                           best->spectrum.unstable);
  return best->x;
}

void run_cycle_continue(const ContinueCliOptions& o, const Model& m, const ContinuationOptions& co,
                        const report::Metadata& meta) {
  // The start orbit: the attractor reached from --x0 or the default start.
  const Vec start = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
  const AttractorResult a = find_attractor(m, start, OrbitOptions{});
  if (a.kind != AttractorKind::Cycle)
    throw NumericalError(fmt::format("the start does not reach a periodic orbit ({}: {}); give "
                                     "another --x0 or use --branch equilibrium",
                                     attractor_kind_name(a.kind), a.message));
  std::cerr << fmt::format("starting from the cycle with period {:.10g} ({})\n", a.orbit.period,
                           a.character.symmetry);
  CycleContinuationOptions cc;
  cc.base = co;
  cc.segments = o.segments;
  const CycleBranch br = continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
  if (br.points.empty()) throw NumericalError(br.status);
  if (!br.failed)  // a failed branch never replaces a file
    write_records(o.output, o.output.output, report::cycle_branch_records(m, br, o.special_only),
                  meta);
  std::cerr << report::cycle_branch_summary(br);
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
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
  co.validate();
  co.check_range(m);
  if (o.branch != "cycle" && o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  if (o.branch == "cycle") {
    CycleContinuationOptions cc;
    cc.base = co;
    cc.segments = o.segments;
    cc.validate();
  }
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  const auto meta = metadata(inv, cases);
  if (o.branch == "cycle") return run_cycle_continue(o, m, co, meta);
  if (o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  const auto br = continue_equilibrium(m, equilibrium_start(m, o.x0), co);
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
  sub->add_option("--segments", opts->segments, "shooting segments (cycle branch)")
      ->capture_default_str();
  sub->add_option("--x0", opts->x0, "start state (default: found by the equilibrium search)");
  sub->add_option("--ds", opts->ds, "first arclength step (0: |to - from| / 200)");
  sub->add_option("--ds-max", opts->ds_max, "largest arclength step (0: |to - from| / 20)");
  sub->add_option("--max-points", opts->max_points, "largest number of branch points")
      ->capture_default_str();
  sub->add_flag("--special-only", opts->special_only, "write only end and special points");
  sub->callback([opts, &inv] { run_continue(*opts, inv); });
}

}  // namespace stsp::cli
