// `stsp continue`: a branch of equilibria (or of periodic orbits) followed in
// one named parameter, with its special points marked in the `type` column.
#include <fmt/format.h>

#include <iostream>
#include <numbers>

#include "cli_common.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/equilibria/equilibria.hpp"
#include "stsp/core/error.hpp"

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
};

// Start of an equilibrium branch: the given state, else the least unstable
// equilibrium the seeded search finds (ties: the first class).
Vec equilibrium_start(const Model& m, const std::string& x0) {
  if (!x0.empty()) return parse_state(x0, m, "--x0");
  const auto res = find_equilibria(m, equilibrium_seeds(m, 200, 1));
  if (res.equilibria.empty())
    throw NumericalError("no equilibrium found from 200 seeds; give a start with --x0");
  const Equilibrium* best = &res.equilibria.front();
  for (const auto& e : res.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  std::cerr << fmt::format("starting from equilibrium class {} ({}, {} unstable eigenvalues)\n",
                           best->symmetry_class, best->spectrum.stability,
                           best->spectrum.unstable);
  return best->x;
}

void write_equilibrium_branch(const ContinueCliOptions& o, const Model& m,
                              const EquilibriumBranch& br) {
  const Format f = o.output.resolve_format();
  std::vector<std::string> cols{"index",    "type",     o.parameter, "stability", "unstable",
                                "residual", "lead_re",  "lead_im",   "omega",     "norm"};
  for (const auto& s : m.state_names()) cols.push_back(s);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, cols, o.output.precision);
  // Hopf frequencies are only known for the located points.
  std::vector<double> omega(br.points.size(), NAN);
  std::size_t sp = 0;
  for (std::size_t k = 0; k < br.points.size() && sp < br.special.size(); ++k)
    if (!br.points[k].type.empty() && br.points[k].type != "EP") omega[k] = br.special[sp++].omega;
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
    if (o.special_only && pt.type.empty()) continue;
    std::vector<Cell> row{static_cast<std::int64_t>(k),
                          pt.type,
                          pt.p,
                          pt.spectrum.stability,
                          static_cast<std::int64_t>(pt.spectrum.unstable),
                          pt.residual,
                          pt.spectrum.eigenvalues[0].real(),
                          pt.spectrum.eigenvalues[0].imag(),
                          pt.type == "H" ? Cell(omega[k]) : Cell(),
                          pt.x.norm()};
    for (Eigen::Index i = 0; i < pt.x.size(); ++i) row.emplace_back(pt.x[i]);
    w.row(row);
  }
  w.finish();
  out.commit();
}

void write_cycle_branch(const ContinueCliOptions& o, const Model& m, const CycleBranch& br) {
  const Format f = o.output.resolve_format();
  std::vector<std::string> cols{"index",     "type",      o.parameter,  "period",   "amplitude",
                                "stability", "outside",   "mult1_abs",  "mult1_arg", "mult2_abs",
                                "mult2_arg", "trivial_dist", "residual", "local_error",
                                "distance",  "tolerance"};
  for (const auto& s : m.state_names()) cols.push_back(s);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, cols, o.output.precision);
  // Special points sit in `points` in the order of `special`.
  std::size_t sp = 0;
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
    const CycleSpecialPoint* s = nullptr;
    if (!pt.type.empty() && pt.type != "EP" && pt.type != "H" && sp < br.special.size())
      s = &br.special[sp++];
    if (o.special_only && pt.type.empty()) continue;
    const auto& fl = pt.floquet;
    // The two largest nontrivial multipliers.
    std::vector<Cell> mult;
    for (Eigen::Index i = 0; i < fl.multipliers.size() && mult.size() < 4; ++i) {
      if (i == fl.trivial) continue;
      mult.emplace_back(std::abs(fl.multipliers[i]));
      mult.emplace_back(std::arg(fl.multipliers[i]));
    }
    while (mult.size() < 4) mult.emplace_back();
    // The Hopf end is the equilibrium the cycle shrank onto.
    const bool hopf = pt.type == "H" && br.hopf_end;
    std::vector<Cell> row{static_cast<std::int64_t>(k),
                          pt.type,
                          pt.p,
                          pt.period,
                          pt.amplitude,
                          hopf ? br.hopf_end->hopf.point.spectrum.stability
                               : stability_name(fl.stability),
                          static_cast<std::int64_t>(pt.outside),
                          mult[0],
                          mult[1],
                          mult[2],
                          mult[3],
                          hopf ? Cell() : Cell(fl.trivial_distance),
                          hopf ? Cell(br.hopf_end->hopf.point.residual) : Cell(pt.residual),
                          hopf ? Cell() : Cell(pt.local_error),
                          s ? Cell(s->distance) : hopf ? Cell(std::abs(br.hopf_end->hopf.critical_re)) : Cell(),
                          s ? Cell(s->tolerance) : Cell()};
    for (Eigen::Index i = 0; i < pt.x0.size(); ++i) row.emplace_back(pt.x0[i]);
    w.row(row);
  }
  w.finish();
  out.commit();
}

// The table, then a summary on stderr: every special point with the check
// it passed, how the branch ended.
void report_cycle_branch(const ContinueCliOptions& o, const Model& m, const CycleBranch& br) {
  if (br.points.empty()) throw NumericalError(br.status);
  write_cycle_branch(o, m, br);
  std::cerr << fmt::format(
      "{} points, {} special ({} steps, {} condensed Jacobians, mesh {} intervals x {} Gauss "
      "points{}); {}\n",
      br.points.size(), br.special.size(), br.steps, br.factorizations, br.intervals, br.degree,
      br.symmetry_order > 1 ? fmt::format(" on 1/{} of the period", br.symmetry_order) : "",
      br.status);
  for (const auto& s : br.special) {
    if (s.type == "UZ") {
      std::cerr << fmt::format("  UZ at {} = {:.12g} (period {:.12g})\n", o.parameter, s.point.p,
                               s.point.period);
      continue;
    }
    std::cerr << fmt::format(
        "  {} at {} = {:.12g} (period {:.10g}; multiplier |mu| = {:.10f}, arg = {:.6f}: {} = "
        "{:.1e} <= {:.1e}{})\n",
        s.type, o.parameter, s.point.p, s.point.period, std::abs(s.critical), std::arg(s.critical),
        s.type == "LPC" ? "|mu - 1|" : "||mu| - 1|", s.distance, s.tolerance,
        s.multiplicity > 1 ? fmt::format(", multiplicity {}", s.multiplicity) : "");
  }
  if (br.hopf_end) {
    const auto& e = *br.hopf_end;
    std::cerr << fmt::format(
        "  ends at the Hopf point {} = {:.12g} of the equilibrium{} (omega = {:.10g}, x{}): the "
        "branch extrapolates to {:.12g} ({:.1e} from it), its period to {:.12g} (2 pi / omega = "
        "{:.12g})\n",
        o.parameter, e.hopf.point.p, e.pattern.empty() ? "" : " with pattern " + e.pattern,
        e.hopf.omega, e.hopf.multiplicity, e.p_extrapolated, std::abs(e.p_extrapolated - e.hopf.point.p),
        e.period_extrapolated, 2 * std::numbers::pi / e.hopf.omega);
  }
  for (const auto& n : br.notes) std::cerr << "  note: " << n << '\n';
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
}

void run_cycle_continue(const ContinueCliOptions& o, const Model& m, const ContinuationOptions& co) {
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
  cc.intervals = o.intervals;
  cc.degree = o.degree;
  if (o.max_period > 0) cc.max_period = o.max_period;
  cc.at = o.at;
  cc.mesh_tolerance = o.mesh_tolerance;
  cc.use_symmetry = !o.full_period;
  cc.max_intervals = std::max(cc.max_intervals, o.intervals);
  report_cycle_branch(o, m, continue_cycle(m, a.orbit.x0(), a.orbit.period, cc));
}

void run_continue(const ContinueCliOptions& o) {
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
  (void)o.output.resolve_format();
  if (o.branch == "cycle") return run_cycle_continue(o, m, co);
  if (o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  const auto br = continue_equilibrium(m, equilibrium_start(m, o.x0), co);
  if (br.points.empty()) throw NumericalError(br.status);
  write_equilibrium_branch(o, m, br);
  std::cerr << fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(),
                           br.status);
  for (const auto& s : br.special) {
    if (s.type == "UZ") {
      std::cerr << fmt::format("  UZ at {} = {:.12g}\n", o.parameter, s.point.p);
      continue;
    }
    std::cerr << fmt::format("  {} at {} = {:.12g} (critical Re = {:.2e}, |Re| <= {:.1e}{}{})\n",
                             s.type, o.parameter, s.point.p, s.critical_re, s.tolerance,
                             s.type == "H" ? fmt::format(", omega = {:.10g}", s.omega) : "",
                             s.multiplicity > 1 ? fmt::format(", multiplicity {}", s.multiplicity)
                                                : "");
  }
  for (const auto& n : br.notes) std::cerr << "  note: " << n << '\n';
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
}

}  // namespace

void register_continue(CLI::App& root) {
  auto opts = std::make_shared<ContinueCliOptions>();
  auto* sub = root.add_subcommand(
      "continue", "pseudo-arclength continuation of a branch in one parameter, with special points");
  opts->model.param_flag = "--set";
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
  sub->add_flag("--full-period", opts->full_period,
                "collocate the whole period even of an orbit with a spatio-temporal symmetry");
  sub->callback([opts] { run_continue(*opts); });
}

}  // namespace stsp::cli
