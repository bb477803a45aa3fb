// `stsp continue`: a branch of equilibria (or of periodic orbits) followed in
// one named parameter, with its special points marked in the `type` column.
#include <fmt/format.h>

#include <iostream>

#include "continue_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/continuation.hpp"

namespace stsp::cli {

namespace {

void run_continue(const ContinueCliOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
  (void)m.parameter(o.parameter);  // unknown names fail before any work
  ContinuationOptions co = continuation_options(o, m);
  ProgressLine progress(o.progress.enabled(), "continue " + o.parameter);
  co.progress = progress.callback();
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
  add_continue_options(*sub, *opts);
  sub->callback([opts, &inv] { run_continue(*opts, inv); });
}

}  // namespace stsp::cli
