#include "cli_common.hpp"

#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/io/parse.hpp"

namespace stsp::cli {

void ModelOptions::add_to(CLI::App& app, bool allow_many) {
  app.add_option("--preset", preset,
                 allow_many ? "paper parameter set: T1, T2, C1, S1, S2, S3, chaos-U1a, chaos-U1b, "
                              "chaos-U4, a comma-separated list, or all"
                            : "paper parameter set: T1, T2, C1, S1, S2, S3, chaos-U1a, chaos-U1b, "
                              "chaos-U4");
  app.add_option("--model", model, "system: stsp, stuart-landau, van-der-pol, lorenz, bautin")
      ->capture_default_str();
  app.add_option("--presets-file", presets_file,
                 "preset table (default: $STSP_DATA_DIR/presets.csv or the source data/)");
  app.add_option("--neurons", neurons, "number of STSP neurons N (>= 2)")->capture_default_str();
  app.add_flag("--static-synapses", static_synapses, "static synapses: u phi = 1 (no STSP)");
  app.add_option("--w0", w0, "excitatory weight w0 (default 190, or the preset's)");
  app.add_option("--z0", z0, "inhibitory weight z0 (default 600, or the preset's)");
  app.add_option("--umax", umax, "maximal Ca level U_max >= 1 (default 1, or the preset's)");
  app.add_option("--gamma", gamma, "membrane relaxation rate Gamma [1/s] (default 20)");
  app.add_option("--a", a, "sigmoid slope a (default 0.4)");
  app.add_option("--tu", tu, "Ca relaxation time T_u [s] (default 0.3)");
  app.add_option("--tphi", tphi, "vesicle relaxation time T_phi [s] (default 0.6)");
  app.add_option("--p", p, "target range factor p in (0, 1] (default 0.5)");
  app.add_option("--r", r, "rod half length R [m] (default 0.25)");
  app.add_option(param_flag, params,
                 "name=value for any parameter of the model (e.g. mu=2 for van-der-pol); "
                 "repeatable");
}

std::vector<ModelCase> ModelOptions::resolve(bool allow_many) const {
  std::vector<ModelCase> cases;
  auto apply_overrides = [&](StspParameters q) {
    q.n = neurons;
    q.static_synapses = static_synapses;
    const std::pair<const char*, const std::optional<double>*> ov[] = {
        {"w0", &w0}, {"z0", &z0}, {"umax", &umax}, {"gamma", &gamma}, {"a", &a},
        {"tu", &tu}, {"tphi", &tphi}, {"p", &p},   {"r", &r}};
    for (const auto& [name, v] : ov)
      if (v->has_value()) q.set(name, **v);
    q.validate();
    return q;
  };
  auto apply_params = [&](Model& m) {
    for (const auto& kv : params) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(fmt::format("{} '{}' must have the form name=value", param_flag, kv));
      const std::string name = kv.substr(0, eq);
      m.set_parameter(name, parse_double(kv.substr(eq + 1), param_flag + " " + name));
    }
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
      c.params = apply_overrides(pr.apply());
      c.model = make_model("stsp", c.params);
      apply_params(*c.model);
      cases.push_back(std::move(c));
    }
    return cases;
  }
  ModelCase c;
  c.label = model == "stsp" ? "custom" : model;
  if (model == "stsp") c.params = apply_overrides(StspParameters{});
  else if (w0 || z0 || umax || gamma || a || tu || tphi || p || r || static_synapses)
    throw InputError(
        fmt::format("STSP parameters do not apply to model '{}'; use {}", model, param_flag));
  c.model = make_model(model, c.params);
  apply_params(*c.model);
  cases.push_back(std::move(c));
  return cases;
}

void IntegratorCliOptions::add_to(CLI::App& app, double default_rtol, double default_atol) {
  rtol = default_rtol;
  atol = default_atol;
  app.add_option("--integrator", method, "bdf, adams (CVODE), dopri5, rosenbrock4 (Boost.Odeint)")
      ->capture_default_str();
  app.add_option("--rtol", rtol, "relative tolerance")->capture_default_str();
  app.add_option("--atol", atol, "absolute tolerance")->capture_default_str();
  app.add_option("--max-step", max_step, "largest internal step [s] (0: no limit)")
      ->capture_default_str();
  app.add_option("--max-steps", max_steps, "internal steps allowed per output interval")
      ->capture_default_str();
}

IntegratorOptions IntegratorCliOptions::resolve() const {
  IntegratorOptions o;
  o.method = parse_method(method);
  o.rtol = rtol;
  o.atol = atol;
  o.max_step = max_step;
  o.max_steps = max_steps;
  o.validate();
  return o;
}

void OutputOptions::add_to(CLI::App& app, const std::string& default_format) {
  format = default_format;
  app.add_option("--format", format, "output format: table, csv, json")->capture_default_str();
  app.add_option("--output,-o", output, "output file (default: standard output)");
  app.add_option("--precision", precision, "significant digits of numbers")->capture_default_str();
}

Format OutputOptions::resolve_format() const {
  if (precision < 1 || precision > 17)
    throw InputError(fmt::format("--precision {} must lie in 1..17", precision));
  return parse_format(format);
}

Vec parse_state(const std::string& text, const Model& m, const std::string& what) {
  const auto v = parse_double_list(text, what);
  if (static_cast<int>(v.size()) != m.dim())
    throw InputError(fmt::format("{} has {} values; model '{}' has {} state variables ({})", what,
                                 v.size(), m.name(), m.dim(), fmt::join(m.state_names(), ",")));
  return Eigen::Map<const Vec>(v.data(), m.dim());
}

}  // namespace stsp::cli
