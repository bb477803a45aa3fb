// `stsp equilibria`: every equilibrium Newton finds from a seeded set of
// starts, with its spectrum, stability and permutation-symmetry class.
#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/report/tables.hpp"
#include "stsp/core/error.hpp"

namespace stsp::cli {

namespace {

struct EquilibriaCliOptions {
  ModelOptions model;
  OutputOptions output;
  ProgressOptions progress;
  int seeds = 200;
  std::uint64_t seed = 1;
  std::vector<std::string> starts;
  bool up_to_symmetry = false;
};

void run_equilibria(const EquilibriaCliOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(true);
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  if (o.seeds < 1) throw InputError(fmt::format("--seeds {} must be >= 1", o.seeds));
  for (const auto& c : cases)
    if (c.model->dim() != cases.front().model->dim())
      throw InputError("all sets must have the same state dimension");
  // Compute everything before the output is opened: a failure writes nothing.
  std::vector<report::Record> rows;
  ProgressLine progress(o.progress.enabled(), "equilibria");
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    auto seeds = equilibrium_seeds(*c.model, o.seeds, o.seed);
    for (const auto& s : o.starts) seeds.push_back(parse_state(s, *c.model, "--start"));
    const auto res = find_equilibria(*c.model, seeds);
    for (auto& r : report::equilibria_records(*c.model, c.label, res, o.up_to_symmetry))
      rows.push_back(std::move(r));
    progress.update(static_cast<double>(ci + 1) / static_cast<double>(cases.size()));
    progress.done();
    // The summary goes to stderr so the table stays machine-readable.
    std::cerr << report::equilibria_summary(c.label, res) << '\n';
  }
  write_records(o.output, o.output.output, rows, metadata(inv, cases));
}

}  // namespace

void register_equilibria(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<EquilibriaCliOptions>();
  auto* sub = root.add_subcommand(
      "equilibria", "all equilibria found by Newton from seeded starts, with spectra and symmetry");
  opts->model.add_to(*sub, true);
  opts->output.add_to(*sub);
  opts->progress.add_to(*sub);
  sub->add_option("--seeds", opts->seeds, "number of seeded Newton starts")->capture_default_str();
  add_seed_option(*sub, opts->seed, "the random Newton starts");
  sub->add_option("--start", opts->starts, "an extra start state x1,x2,... (repeatable)");
  sub->add_flag("--up-to-symmetry", opts->up_to_symmetry,
                "one row per permutation-symmetry class instead of every copy");
  sub->callback([opts, &inv] { run_equilibria(*opts, inv); });
}

}  // namespace stsp::cli
