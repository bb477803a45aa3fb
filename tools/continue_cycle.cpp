// `stsp continue --branch cycle`: the cycle branch from the attractor of a
// start, from a Hopf point of the equilibrium branch, or switched at a PD or
// BPC point.
#include <fmt/format.h>

#include <iostream>

#include "continue_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/report/continuation.hpp"

namespace stsp::cli {

namespace {

void finish_cycle_branch(const ContinueCliOptions& o, const Model& m, const CycleBranch& br,
                         const report::Metadata& meta) {
  if (br.points.empty()) throw NumericalError(br.status);
  if (!br.failed)  // a failed branch never replaces a file
    write_records(o.output, o.output.output, report::cycle_branch_records(m, br, o.special_only),
                  meta);
  std::cerr << report::cycle_branch_summary(br);
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
}

}  // namespace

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
  if (o.switch_at > 0) br = switched_branch(m, br, o.switch_at, o.parameter, cc, o.direction);
  finish_cycle_branch(o, m, br, meta);
}

}  // namespace stsp::cli
