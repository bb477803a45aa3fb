// `stsp curve --branch cycle`: an LPC, PD or NS point of the cycle branch
// from the attractor of a start (or of the branch switched from it),
// followed in a second parameter.
#include <fmt/format.h>

#include <iostream>

#include "curve_options.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/report/continuation.hpp"
#include "stsp/report/curve.hpp"

namespace stsp::cli {

void run_cycle_curve(const CurveCliOptions& o, const Model& m, CurveOptions co,
                     ContinuationOptions bo, const report::Metadata& meta) {
  const Vec start = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
  const AttractorResult a = find_attractor(m, start, OrbitOptions{});
  if (a.kind != AttractorKind::Cycle)
    throw NumericalError(fmt::format("the start does not reach a periodic orbit ({}: {}); give "
                                     "another --x0",
                                     attractor_kind_name(a.kind), a.message));
  std::cerr << fmt::format("starting from the cycle with period {:.10g} ({})\n", a.orbit.period,
                           a.character.symmetry);
  CycleBranch br;
  {
    ProgressLine progress(o.progress.enabled(), "curve: branch in " + o.start);
    CycleContinuationOptions cc;
    bo.progress = progress.callback();
    cc.base = bo;
    br = continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
    if (o.switch_at > 0) br = switched_branch(m, br, o.switch_at, o.start, cc, o.direction);
  }
  int seen = 0;
  const CycleSpecialPoint* sp = nullptr;
  for (const auto& s : br.special)
    if (s.type == o.type && ++seen == o.index) sp = &s;
  if (!sp) {
    std::cerr << report::cycle_branch_summary(br);
    throw NumericalError(fmt::format("{} point {} is not on the cycle branch in {} to {} (it has {})",
                                     o.type, o.index, o.start, o.start_to, seen));
  }
  std::cerr << fmt::format("starting from the {} at {} = {:.12g} (period {:.10g})\n", o.type,
                           o.start, sp->point.p, sp->point.period);
  CycleCurve cv;
  {
    ProgressLine progress(o.progress.enabled(), "curve " + o.type + " in " + o.vary);
    co.progress = progress.callback();
    cv = continue_cycle_curve(m, *sp, co);
  }
  if (cv.points.empty()) throw NumericalError(cv.status);
  if (!cv.failed)  // a failed curve never replaces a file
    write_records(o.output, o.output.output, report::cycle_curve_records(m, cv, o.special_only),
                  meta);
  std::cerr << report::cycle_curve_summary(cv);
  if (cv.failed) throw NumericalError("curve incomplete: " + cv.status);
}

}  // namespace stsp::cli
