// `stsp equilibria`: every equilibrium Newton finds from a seeded set of
// starts, with its spectrum, stability and permutation-symmetry class.
#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "stsp/equilibria/equilibria.hpp"
#include "stsp/core/error.hpp"

namespace stsp::cli {

namespace {

struct EquilibriaCliOptions {
  ModelOptions model;
  OutputOptions output;
  int seeds = 200;
  std::uint64_t random_seed = 1;
  std::vector<std::string> starts;
  bool up_to_symmetry = false;
};

void run_equilibria(const EquilibriaCliOptions& o) {
  auto cases = o.model.resolve(true);
  const Format f = o.output.resolve_format();
  check_output_path(o.output.output);
  if (o.seeds < 1) throw InputError(fmt::format("--seeds {} must be >= 1", o.seeds));
  const int dim = cases.front().model->dim();
  for (const auto& c : cases)
    if (c.model->dim() != dim) throw InputError("all sets must have the same state dimension");
  // Compute everything before the output is opened: a failure writes nothing.
  std::vector<EquilibriaResult> results;
  for (const auto& c : cases) {
    auto seeds = equilibrium_seeds(*c.model, o.seeds, o.random_seed);
    for (const auto& s : o.starts) seeds.push_back(parse_state(s, *c.model, "--start"));
    results.push_back(find_equilibria(*c.model, seeds));
  }
  std::vector<std::string> cols{"set",   "id",       "class",    "copies", "pattern",
                                "stability", "unstable", "residual", "hits"};
  const Model& m0 = *cases.front().model;
  for (int k = 1; k <= dim; ++k) {
    cols.push_back(fmt::format("re{}", k));
    cols.push_back(fmt::format("im{}", k));
  }
  for (const auto& s : m0.state_names()) cols.push_back(s);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, cols, o.output.precision);
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& r = results[ci];
    int last_class = -1, id = 0;
    for (const auto& e : r.equilibria) {
      if (o.up_to_symmetry && e.symmetry_class == last_class) continue;
      last_class = e.symmetry_class;
      std::vector<Cell> row{cases[ci].label,
                            static_cast<std::int64_t>(id++),
                            static_cast<std::int64_t>(e.symmetry_class),
                            e.symmetry.copies,
                            e.symmetry.pattern,
                            e.spectrum.stability,
                            static_cast<std::int64_t>(e.spectrum.unstable),
                            e.residual,
                            static_cast<std::int64_t>(e.hits)};
      for (Eigen::Index k = 0; k < dim; ++k) {
        row.emplace_back(e.spectrum.eigenvalues[k].real());
        row.emplace_back(e.spectrum.eigenvalues[k].imag());
      }
      for (Eigen::Index k = 0; k < dim; ++k) row.emplace_back(e.x[k]);
      w.row(row);
    }
    // The summary goes to stderr so the table stays machine-readable.
    std::cerr << fmt::format("{}: {} of {} seeds converged; {} equilibria in {} symmetry classes",
                             cases[ci].label, r.converged, r.seeds, r.equilibria.size(), r.classes);
    for (const auto& fl : r.failures) std::cerr << "; " << fl;
    std::cerr << '\n';
  }
  w.finish();
  out.commit();
}

}  // namespace

void register_equilibria(CLI::App& root) {
  auto opts = std::make_shared<EquilibriaCliOptions>();
  auto* sub = root.add_subcommand(
      "equilibria", "all equilibria found by Newton from seeded starts, with spectra and symmetry");
  opts->model.add_to(*sub, true);
  opts->output.add_to(*sub);
  sub->add_option("--seeds", opts->seeds, "number of seeded Newton starts")->capture_default_str();
  sub->add_option("--random-seed", opts->random_seed, "seed of the random starts")
      ->capture_default_str();
  sub->add_option("--start", opts->starts, "an extra start state x1,x2,... (repeatable)");
  sub->add_flag("--up-to-symmetry", opts->up_to_symmetry,
                "one row per permutation-symmetry class instead of every copy");
  sub->callback([opts] { run_equilibria(*opts); });
}

}  // namespace stsp::cli
