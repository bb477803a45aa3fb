// `stsp orbit`: the attractor reached from a start (or the distinct
// attractors reached from K seeded random starts) of each parameter set:
// periodic orbits by shooting with their Floquet multipliers, character and
// symmetry, or equilibria with their spectrum.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"

namespace stsp::cli {

namespace {

struct OrbitCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;  // the shooting integrator
  OutputOptions output;
  std::string x0;
  int segments = 1, max_iterations = 40, samples = 1200, starts = 0;
  double tolerance = 1e-9, transient_rtol = 1e-9, t_max = 2000.0, max_period_change = 0.5;
  std::uint64_t seed = 1;
  std::string orbit_file;
  bool multipliers = false;
};

Cell num(double v) { return std::isfinite(v) ? Cell(v) : Cell(); }

struct Row {
  std::string label;
  int attractor = 0, reached = 1, tried = 1;
  AttractorResult a;
};

void run_orbit(const OrbitCliOptions& o) {
  auto cases = o.model.resolve(true);
  const Format f = o.output.resolve_format();
  check_output_path(o.output.output);
  check_output_path(o.orbit_file);
  OrbitOptions oo;
  oo.shooting.integrator = o.integrator.resolve();
  oo.shooting.segments = o.segments;
  oo.shooting.tolerance = o.tolerance;
  oo.shooting.max_iterations = o.max_iterations;
  oo.shooting.max_period_change = o.max_period_change;
  oo.transient.integrator.rtol = o.transient_rtol;
  oo.transient.integrator.atol = o.transient_rtol * 1e-2;
  oo.transient.t_max = o.t_max;
  oo.samples = o.samples;
  oo.validate();
  if (o.starts < 0) throw InputError(fmt::format("--starts {} must be >= 0", o.starts));
  if (!o.x0.empty() && (cases.size() != 1 || o.starts > 0))
    throw InputError("--x0 takes one parameter set and no --starts");
  const int dim = cases.front().model->dim();
  for (const auto& c : cases)
    if (c.model->dim() != dim) throw InputError("all sets must have the same state dimension");

  // Everything is computed before the output is opened: a failure of a
  // single run writes nothing and ends with a non-zero status.
  std::vector<Row> rows;
  for (const auto& c : cases) {
    const Model& m = *c.model;
    if (o.starts == 0) {
      const Vec start = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
      rows.push_back({c.label, 0, 1, 1, find_attractor(m, start, oo)});
      continue;
    }
    const auto classes = attractor_census(m, random_initial_states(m, o.starts, o.seed), oo);
    for (std::size_t k = 0; k < classes.size(); ++k)
      rows.push_back({c.label, static_cast<int>(k), static_cast<int>(classes[k].starts.size()),
                      o.starts, classes[k].representative});
  }
  const bool single = rows.size() == 1 && o.starts == 0;
  if (single) {
    const auto& a = rows.front().a;
    if (a.kind == AttractorKind::Failed || a.kind == AttractorKind::Unresolved)
      throw NumericalError(fmt::format("{}: {}: {}{}", rows.front().label,
                                       attractor_kind_name(a.kind), a.message,
                                       a.orbit.residual_norm > 0 &&
                                               a.message.find("residual") == std::string::npos
                                           ? fmt::format(" (residual {:.3g})", a.orbit.residual_norm)
                                           : ""));
  }

  const Model& m0 = *cases.front().model;
  const int units = m0.units() > 0 ? m0.units() : dim;
  const auto names = m0.state_names();
  std::vector<std::string> cols{"set", "attractor", "starts", "kind", "status", "period_s",
                                "residual", "tolerance", "iterations", "termination", "segments",
                                "returns", "mu_trivial_err", "trivial_align", "mu_agreement",
                                "qr_max_block", "mu_lead_abs",
                                "mu_lead_arg", "lead_kind", "stability", "eq_lead_re",
                                "eq_lead_im", "symmetry", "rotating_wave_dev", "peak_order"};
  for (int i = 0; i < units; ++i) {
    cols.push_back(names[i] + "_mean");
    cols.push_back(names[i] + "_amp");
  }
  if (o.multipliers)
    for (int k = 1; k <= dim; ++k) {
      cols.push_back(fmt::format("mu{}_abs", k));
      cols.push_back(fmt::format("mu{}_arg", k));
      cols.push_back(fmt::format("exp{}", k));
    }

  OutputFile out(o.output.output);
  std::unique_ptr<OutputFile> orbit_out;
  if (!o.orbit_file.empty()) orbit_out = std::make_unique<OutputFile>(o.orbit_file);
  TableWriter w(out.stream(), f, cols, o.output.precision);
  int failed = 0;
  for (const auto& r : rows) {
    const auto& a = r.a;
    const bool cycle = a.kind == AttractorKind::Cycle, eq = a.kind == AttractorKind::Equilibrium;
    if (a.kind == AttractorKind::Failed) ++failed;
    std::vector<Cell> row{r.label, static_cast<std::int64_t>(r.attractor),
                          fmt::format("{}/{}", r.reached, r.tried), attractor_kind_name(a.kind),
                          a.message};
    // The shooting record is kept for failed solves too, so their residual shows.
    const bool shot = cycle || a.orbit.iterations > 0 || a.orbit.residual_norm > 0;
    row.push_back(cycle ? Cell(a.orbit.period) : Cell());
    row.push_back(shot ? Cell(a.orbit.residual_norm) : Cell());
    row.push_back(shot ? Cell(a.orbit.tolerance_used) : Cell());
    row.push_back(shot ? Cell(static_cast<std::int64_t>(a.orbit.iterations)) : Cell());
    row.push_back(shot ? Cell(a.orbit.termination) : Cell());
    row.push_back(shot ? Cell(static_cast<std::int64_t>(a.orbit.states.cols())) : Cell());
    // Section crossings per period of the transient's first guess (period-k returns).
    row.push_back(a.transient.returns > 0 ? Cell(static_cast<std::int64_t>(a.transient.returns))
                                          : Cell());
    const auto& fl = a.floquet;
    const bool lead = cycle && fl.leading >= 0;
    row.push_back(cycle ? Cell(fl.trivial_distance) : Cell());
    row.push_back(cycle ? Cell(fl.trivial_alignment) : Cell());
    // Periodic QR against the formed monodromy's eigenvalues where both
    // resolve them; a block above 2 means the periodic QR did not settle.
    row.push_back(cycle ? num(fl.method_agreement) : Cell());
    row.push_back(cycle && fl.periodic.factors > 0
                      ? Cell(static_cast<std::int64_t>(fl.periodic.max_block))
                      : Cell());
    row.push_back(lead ? Cell(fl.modulus[fl.leading]) : Cell());
    row.push_back(lead ? Cell(fl.argument[fl.leading]) : Cell());
    row.push_back(lead ? Cell(fl.leading_kind) : Cell());
    row.push_back(cycle ? Cell(stability_name(fl.stability))
                  : eq  ? Cell(stability_name(a.equilibrium.stability))
                        : Cell());
    row.push_back(eq ? Cell(a.equilibrium.eigenvalues[0].real()) : Cell());
    row.push_back(eq ? Cell(a.equilibrium.eigenvalues[0].imag()) : Cell());
    row.push_back(cycle ? Cell(a.character.symmetry) : eq ? Cell(a.equilibrium.symmetry) : Cell());
    row.push_back(cycle && m0.units() > 0 ? num(a.character.rotating_wave_deviation) : Cell());
    if (cycle) {
      std::string order;
      for (int i : a.character.peak_order) order += (order.empty() ? "" : "-") + std::to_string(i + 1);
      row.push_back(order);
    } else {
      row.push_back(Cell());
    }
    for (int i = 0; i < units; ++i) {
      row.push_back(cycle ? Cell(a.character.mean[i]) : eq ? Cell(a.equilibrium.x[i]) : Cell());
      row.push_back(cycle ? Cell(a.character.amplitude[i]) : eq ? Cell(0.0) : Cell());
    }
    if (o.multipliers)
      for (int k = 0; k < dim; ++k) {
        row.push_back(cycle ? Cell(fl.modulus[k]) : Cell());
        row.push_back(cycle ? Cell(fl.argument[k]) : Cell());
        row.push_back(cycle ? num(fl.exponents[k]) : Cell());
      }
    w.row(row);
  }
  w.finish();
  if (orbit_out) {
    std::vector<std::string> oc{"set", "attractor", "t"};
    for (const auto& s : names) oc.push_back(s);
    TableWriter ow(orbit_out->stream(), Format::Csv, oc, 12);
    for (const auto& r : rows) {
      if (r.a.kind != AttractorKind::Cycle) continue;
      const auto& s = r.a.character.samples;
      for (std::size_t k = 0; k < s.t.size(); ++k) {
        std::vector<Cell> row{r.label, static_cast<std::int64_t>(r.attractor), s.t[k]};
        for (int i = 0; i < dim; ++i) row.push_back(s.x(i, static_cast<Eigen::Index>(k)));
        ow.row(row);
      }
    }
    ow.finish();
  }
  out.commit();
  if (orbit_out) orbit_out->commit();
  if (failed > 0)
    std::cerr << fmt::format("stsp orbit: {} of {} rows failed (see the status column)\n", failed,
                             rows.size());
}

}  // namespace

void register_orbit(CLI::App& root) {
  auto opts = std::make_shared<OrbitCliOptions>();
  auto* sub = root.add_subcommand(
      "orbit", "periodic orbits (shooting, Floquet multipliers, symmetry) or equilibria reached "
               "from a start, or the distinct attractors from --starts K random states");
  opts->model.add_to(*sub, true);
  opts->integrator.add_to(*sub, 1e-10, 1e-12);
  opts->integrator.method = "dopri5";
  opts->output.add_to(*sub);
  sub->add_option("--x0", opts->x0, "start state (default: the model's default start)");
  sub->add_option("--starts", opts->starts,
                  "K > 0: K seeded random starts; one row per distinct attractor (up to symmetry)")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "seed of the random starts")->capture_default_str();
  sub->add_option("--segments", opts->segments, "shooting segments (1: single shooting)")
      ->capture_default_str();
  sub->add_option("--tolerance", opts->tolerance,
                  "converged when |residual|_2 <= tolerance * (1 + |x0|_inf)")
      ->capture_default_str();
  sub->add_option("--max-iterations", opts->max_iterations, "Ceres iterations allowed")
      ->capture_default_str();
  sub->add_option("--max-period-change", opts->max_period_change,
                  "fail when the period leaves [T/(1+f), T(1+f)] of the transient's guess T")
      ->capture_default_str();
  sub->add_option("--transient-rtol", opts->transient_rtol,
                  "rtol of the Dopri5 transient run that finds the first guess")
      ->capture_default_str();
  sub->add_option("--t-max", opts->t_max, "give up the transient after this model time [s]")
      ->capture_default_str();
  sub->add_option("--samples", opts->samples, "samples per period (a multiple of 12)")
      ->capture_default_str();
  sub->add_flag("--multipliers", opts->multipliers,
                "add |mu|, arg mu and ln|mu|/T of every Floquet multiplier");
  sub->add_option("--orbit-file", opts->orbit_file,
                  "write each converged orbit, sampled over one period, as CSV to this file");
  sub->callback([opts] { run_orbit(*opts); });
}

}  // namespace stsp::cli
