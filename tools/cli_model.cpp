#include "cli_model.hpp"

#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/io/parse.hpp"
#include "stsp/model/factory.hpp"

namespace stsp::cli {

void ModelOptions::add_to(CLI::App& app, bool allow_many) {
  app.add_option("--preset", preset,
                 allow_many ? "paper parameter set: T1, T2, C1, S1, S2, S3, chaos-U1a, chaos-U1b, "
                              "chaos-U4, a comma-separated list, or all"
                            : "paper parameter set: T1, T2, C1, S1, S2, S3, chaos-U1a, chaos-U1b, "
                              "chaos-U4")
      ->check(non_empty());
  app.add_option("--model", model, "system: stsp, stuart-landau, van-der-pol, lorenz, bautin, bogdanov-takens")
      ->capture_default_str();
  app.add_option("--presets-file", presets_file,
                 "preset table (default: presets.csv in $STSP_DATA_DIR, else in the "
                 "installation's share/stsp)")
      ->check(non_empty());
  app.add_option("--neurons", neurons, "number of STSP neurons N (>= 2)")->capture_default_str();
  app.add_flag("--static-synapses", static_synapses, "static synapses: u phi = 1 (no STSP)");
  app.add_option("--w0", w0, "excitatory weight w0 (default 190, or the preset's); = --set w0=");
  app.add_option("--z0", z0, "inhibitory weight z0 (default 600, or the preset's); = --set z0=");
  app.add_option("--umax", umax, "maximal Ca level U_max >= 1 (default 1, or the preset's)");
  app.add_option("--set", set,
                 "name=value for any model parameter, repeatable: w0, z0, umax, gamma [1/s], a, "
                 "tu [s], tphi [s], p, r [m] for stsp; mu for van-der-pol; lambda, omega; "
                 "sigma, rho, beta; beta1, beta2");
}

std::vector<ModelCase> ModelOptions::resolve(bool allow_many) const {
  std::vector<ModelCase> cases;
  // Shorthands first, then --set in the order given (a later value wins).
  std::vector<std::pair<std::string, double>> sets;
  for (const auto& [name, v] : {std::pair{"w0", &w0}, std::pair{"z0", &z0}, std::pair{"umax", &umax}})
    if (v->has_value()) sets.emplace_back(name, **v);
  for (auto& nv : parse_assignments(set, "--set")) sets.push_back(std::move(nv));
  auto stsp_params = [&](StspParameters q) {
    q.n = neurons;
    q.static_synapses = static_synapses;
    for (const auto& [name, v] : sets) q.set(name, v);
    q.validate();
    return q;
  };
  if (!preset.empty()) {
    if (model != "stsp")
      throw InputError(fmt::format("--preset applies to the stsp model, not to '{}'", model));
    const auto table = presets_file.empty() ? load_presets() : load_presets(presets_file);
    const auto chosen = select_presets(table, preset);
    if (!allow_many && chosen.size() != 1)
      throw InputError(fmt::format("--preset '{}' selects {} sets; this command takes one", preset,
                                   chosen.size()));
    for (const auto& pr : chosen) {
      ModelCase c;
      c.label = pr.name;
      c.preset = pr;
      c.params = stsp_params(pr.apply());
      c.model = make_model("stsp", c.params);
      cases.push_back(std::move(c));
    }
    return cases;
  }
  ModelCase c;
  c.label = model == "stsp" ? "custom" : model;
  if (model == "stsp") {
    c.params = stsp_params(StspParameters{});
    c.model = make_model(model, c.params);
  } else {
    if (w0 || z0 || umax || static_synapses || neurons != 3)
      throw InputError(fmt::format(
          "--w0, --z0, --umax, --neurons and --static-synapses apply to the stsp model, not to "
          "'{}'; use --set",
          model));
    c.model = make_model(model, c.params);
    for (const auto& [name, v] : sets) c.model->set_parameter(name, v);
  }
  cases.push_back(std::move(c));
  return cases;
}

report::Metadata metadata(const Invocation& inv, const std::vector<ModelCase>& cases) {
  report::Metadata meta;
  meta.command = inv.command_line;
  for (const auto& c : cases) meta.parameters.push_back(report::set_parameters(c.label, *c.model));
  return meta;
}

Vec equilibrium_start(const Model& m, const std::string& x0) {
  if (!x0.empty()) return parse_state(x0, m, "--x0");
  const auto res = find_equilibria(m, equilibrium_seeds(m, 200, 1));
  const FoundEquilibrium* best = least_unstable(res);
  if (!best) throw NumericalError("no equilibrium found from 200 seeds; give a start with --x0");
  std::cerr << fmt::format("starting from equilibrium class {} ({}, {} unstable eigenvalues)\n",
                           best->symmetry_class, stability_name(best->spectrum.stability),
                           best->spectrum.unstable);
  return best->x;
}

}  // namespace stsp::cli
