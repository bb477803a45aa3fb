// `stsp orbit`: the attractor reached from a start of each parameter set, or
// the distinct attractors reached from --starts K seeded random starts.
#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/orbit.hpp"

namespace stsp::cli {

namespace {

struct OrbitCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;  // the shooting integrator
  OutputOptions output;
  ProgressOptions progress;
  std::string x0, orbit_file;
  int segments = 1, max_iterations = 40, samples = 1200, starts = 0;
  double tolerance = 1e-9, transient_rtol = 1e-9, t_max = 2000.0, max_period_change = 0.5;
  std::uint64_t seed = 1;
  bool multipliers = false;
};

OrbitOptions orbit_options(const OrbitCliOptions& o) {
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
  return oo;
}

void run_orbit(const OrbitCliOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(true);
  (void)o.output.resolve_format();
  const OrbitOptions oo = orbit_options(o);
  if (o.starts < 0) throw InputError(fmt::format("--starts {} must be >= 0", o.starts));
  if (!o.x0.empty() && (cases.size() != 1 || o.starts > 0))
    throw InputError("--x0 takes one parameter set and no --starts");
  for (const auto& c : cases)
    if (c.model->dim() != cases.front().model->dim())
      throw InputError("all sets must have the same state dimension");

  // Both outputs are opened before the work (a bad path fails first) and
  // committed after it: a failed single run writes nothing.
  OutputFile out(o.output.output);
  std::unique_ptr<OutputFile> orbit_out;
  if (!o.orbit_file.empty()) orbit_out = std::make_unique<OutputFile>(o.orbit_file);
  std::vector<report::Record> rows, samples;
  int failed = 0;
  ProgressLine progress(o.progress.enabled() && o.starts > 0, "orbit");
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const Model& m = *c.model;
    std::vector<std::pair<report::AttractorRowId, AttractorResult>> found;
    if (o.starts == 0) {
      const Vec start = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
      found.push_back({{c.label, 0, 1, 1}, find_attractor(m, start, oo)});
      if (cases.size() == 1 && (found.front().second.kind == AttractorKind::Failed ||
                                found.front().second.kind == AttractorKind::Unresolved))
        throw NumericalError(report::attractor_failure(found.front().first, found.front().second));
    } else {
      const auto classes = attractor_census(m, random_initial_states(m, o.starts, o.seed), oo);
      for (std::size_t k = 0; k < classes.size(); ++k)
        found.push_back({{c.label, static_cast<int>(k), static_cast<int>(classes[k].starts.size()),
                          o.starts},
                         classes[k].representative});
    }
    for (const auto& [id, a] : found) {
      if (a.kind == AttractorKind::Failed) ++failed;
      rows.push_back(report::attractor_record(m, id, a, o.multipliers));
      for (auto& s : report::orbit_sample_records(m, id, a)) samples.push_back(std::move(s));
    }
    progress.update(static_cast<double>(ci + 1) / static_cast<double>(cases.size()));
  }
  progress.done();
  const auto meta = metadata(inv, cases);
  write_records(o.output, out, rows, meta);
  if (orbit_out) {
    OutputOptions csv = o.output;
    csv.format = "csv";
    csv.precision = 12;
    write_records(csv, *orbit_out, samples, meta);
  }
  if (failed > 0)
    std::cerr << fmt::format("stsp orbit: {} of {} rows failed (see the status column)\n", failed,
                             rows.size());
}

}  // namespace

void register_orbit(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<OrbitCliOptions>();
  auto* sub = root.add_subcommand(
      "orbit", "periodic orbits (shooting, Floquet multipliers, symmetry) or equilibria reached "
               "from a start, or the distinct attractors from --starts K random states");
  opts->model.add_to(*sub, true);
  opts->integrator.add_to(*sub, 1e-10, 1e-12);
  opts->integrator.method = "dopri5";
  opts->output.add_to(*sub);
  opts->progress.add_to(*sub);
  sub->add_option("--x0", opts->x0, "start state (default: the model's default start)")
      ->check(non_empty());
  sub->add_option("--starts", opts->starts,
                  "K > 0: K seeded random starts; one row per distinct attractor (up to symmetry)")
      ->capture_default_str();
  add_seed_option(*sub, opts->seed, "the random starts");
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
                  "write each converged orbit, sampled over one period, as CSV to this file")
      ->check(non_empty());
  sub->callback([opts, &inv] { run_orbit(*opts, inv); });
}

}  // namespace stsp::cli
