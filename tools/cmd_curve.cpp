// `stsp curve`: a codimension-one bifurcation point of a one-parameter
// branch, followed in a second parameter: Hopf or fold points of equilibria
// (with the codimension-two points on the curve marked in the `type`
// column), or folds and period doublings of cycles (curve_cycle.cpp).
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "curve_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/continuation.hpp"
#include "stsp/report/curve.hpp"

namespace stsp::cli {

namespace {

void run_curve(const CurveCliOptions& o, const Invocation& inv) {
  const std::string branch = curve_branch(o);
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
  const CurveOptions co = curve_options(o, m);
  ContinuationOptions bo = start_branch_options(o, m);
  (void)o.progress.enabled();  // a bad mode fails before any work
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  const auto meta = metadata(inv, cases);
  if (branch == "cycle") return run_cycle_curve(o, m, co, bo, meta);

  const Vec x0 = equilibrium_start(m, o.x0);
  EquilibriumBranch br;
  {
    ProgressLine progress(o.progress.enabled(), "curve: branch in " + o.start);
    bo.progress = progress.callback();
    br = continue_equilibrium(m, x0, bo);
  }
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
      "curve",
      "a Hopf or fold point of equilibria, or a fold (LPC) or period doubling (PD) of cycles, "
      "continued in a second parameter");
  add_curve_options(*sub, *opts);
  sub->callback([opts, &inv] { run_curve(*opts, inv); });
}

}  // namespace stsp::cli
