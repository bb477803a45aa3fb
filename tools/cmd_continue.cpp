// `stsp continue`: a branch of equilibria (or of periodic orbits) followed in
// one named parameter, with its special points marked in the `type` column.
#include <fmt/format.h>

#include <iostream>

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
  if (!br.failed) out.commit();  // a failed branch never replaces a file
}

void write_cycle_branch(const ContinueCliOptions& o, const Model& m, const CycleBranch& br) {
  const Format f = o.output.resolve_format();
  std::vector<std::string> cols{"index",   "type",     o.parameter, "period",     "amplitude",
                                "stability", "outside", "mult1_abs", "mult1_arg", "mult2_abs",
                                "mult2_arg", "trivial_dist", "residual"};
  for (const auto& s : m.state_names()) cols.push_back(s);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, cols, o.output.precision);
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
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
    std::vector<Cell> row{static_cast<std::int64_t>(k), pt.type, pt.p, pt.period, pt.amplitude,
                          stability_name(fl.stability), static_cast<std::int64_t>(pt.outside),
                          mult[0], mult[1], mult[2], mult[3], fl.trivial_distance, pt.residual};
    for (Eigen::Index i = 0; i < pt.x0.size(); ++i) row.emplace_back(pt.x0[i]);
    w.row(row);
  }
  w.finish();
  if (!br.failed) out.commit();  // a failed branch never replaces a file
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
  cc.segments = o.segments;
  const CycleBranch br = continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
  if (br.points.empty()) throw NumericalError(br.status);
  write_cycle_branch(o, m, br);
  std::cerr << fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(),
                           br.status);
  for (const auto& s : br.special)
    std::cerr << fmt::format("  {} at {} = {:.10g} (critical multiplier |mu| = {:.8f}, arg = {:.6f})\n",
                             s.type, o.parameter, s.point.p, std::abs(s.critical),
                             std::arg(s.critical));
  if (br.failed) throw NumericalError("branch incomplete: " + br.status);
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
  co.validate();
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  if (o.branch == "cycle") return run_cycle_continue(o, m, co);
  if (o.branch != "equilibrium")
    throw InputError(fmt::format("--branch '{}' is not one of: cycle, equilibrium", o.branch));
  const auto br = continue_equilibrium(m, equilibrium_start(m, o.x0), co);
  if (br.points.empty()) throw NumericalError(br.status);
  write_equilibrium_branch(o, m, br);
  std::cerr << fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(),
                           br.status);
  for (const auto& s : br.special)
    std::cerr << fmt::format("  {} at {} = {:.10g} (critical Re = {:.2e}{})\n", s.type,
                             o.parameter, s.point.p, s.critical_re,
                             s.type == "H" ? fmt::format(", omega = {:.8g}, x{}", s.omega,
                                                         s.multiplicity)
                                           : "");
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
  sub->add_option("--segments", opts->segments, "shooting segments (cycle branch)")
      ->capture_default_str();
  sub->add_option("--x0", opts->x0, "start state (default: found by the equilibrium search)");
  sub->add_option("--ds", opts->ds, "first arclength step (0: |to - from| / 200)");
  sub->add_option("--ds-max", opts->ds_max, "largest arclength step (0: |to - from| / 20)");
  sub->add_option("--max-points", opts->max_points, "largest number of branch points")
      ->capture_default_str();
  sub->add_flag("--special-only", opts->special_only, "write only end and special points");
  sub->callback([opts] { run_continue(*opts); });
}

}  // namespace stsp::cli
