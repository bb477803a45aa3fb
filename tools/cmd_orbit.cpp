// `stsp orbit`: the attractor reached from a start of each parameter set, or
// the distinct attractors reached from --starts K seeded random starts.
#include <fmt/format.h>

#include <iostream>

#include "orbit_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/orbit.hpp"

namespace stsp::cli {

namespace {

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
  add_orbit_options(*sub, *opts);
  sub->callback([opts, &inv] { run_orbit(*opts, inv); });
}

}  // namespace stsp::cli
