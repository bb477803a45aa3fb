#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <iostream>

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
  app.add_option("--model", model, "system: stsp, stuart-landau, van-der-pol, lorenz, bautin")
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
                 "sigma, rho, beta");
}

std::vector<std::pair<std::string, double>> parse_sets(const std::vector<std::string>& set) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& kv : set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--set '{}' must have the form name=value", kv));
    const std::string name = kv.substr(0, eq);
    out.emplace_back(name, parse_double(kv.substr(eq + 1), "--set " + name));
  }
  return out;
}

std::vector<ModelCase> ModelOptions::resolve(bool allow_many) const {
  std::vector<ModelCase> cases;
  // Shorthands first, then --set in the order given (a later value wins).
  std::vector<std::pair<std::string, double>> sets;
  for (const auto& [name, v] : {std::pair{"w0", &w0}, std::pair{"z0", &z0}, std::pair{"umax", &umax}})
    if (v->has_value()) sets.emplace_back(name, **v);
  for (auto& nv : parse_sets(set)) sets.push_back(std::move(nv));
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
  app.add_option("--linear-solver", linear_solver,
                 fmt::format("Newton solver of bdf/adams: dense (LU), krylov (GMRES with the "
                             "network's O(N) structured solve), auto (krylov from {} state "
                             "components)",
                             kKrylovFromDim))
      ->capture_default_str();
}

IntegratorOptions IntegratorCliOptions::resolve() const {
  IntegratorOptions o;
  o.method = parse_method(method);
  o.rtol = rtol;
  o.atol = atol;
  o.max_step = max_step;
  o.max_steps = max_steps;
  o.linear_solver = parse_linear_solver(linear_solver);
  o.validate();
  return o;
}

void OutputOptions::add_to(CLI::App& app, const std::string& default_format) {
  format = default_format;
  app.add_option("--format", format, "output format: table, csv, json")->capture_default_str();
  app.add_option("--output,-o", output, "output file (default: standard output; - as well)")
      ->check(non_empty());
  app.add_option("--precision", precision, "significant digits of numbers (1..17)")
      ->capture_default_str();
}

Format OutputOptions::resolve_format() const {
  if (precision < 1 || precision > 17)
    throw InputError(fmt::format("--precision {} must lie in 1..17", precision));
  return parse_format(format);
}

void write_records(const OutputOptions& o, OutputFile& out, const std::vector<report::Record>& rows,
                   const report::Metadata& meta) {
  report::ReportWriter w(out.stream(), o.resolve_format(), report::columns_of(rows), o.precision,
                         meta);
  for (const auto& r : rows) w.write(r);
  w.finish();
  out.commit();
}

void write_records(const OutputOptions& o, const std::string& path,
                   const std::vector<report::Record>& rows, const report::Metadata& meta) {
  (void)o.resolve_format();
  OutputFile out(path);
  write_records(o, out, rows, meta);
}

void ProgressOptions::add_to(CLI::App& app) {
  app.add_option("--progress", mode,
                 "progress on stderr: auto (when stderr is a terminal), always, never")
      ->capture_default_str();
}

bool ProgressOptions::enabled() const {
  if (mode == "always") return true;
  if (mode == "never") return false;
  if (mode == "auto") return ::isatty(STDERR_FILENO) != 0;
  throw InputError(fmt::format("--progress '{}' is unknown (known: auto, always, never)", mode));
}

void ProgressLine::update(double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(100.0 * fraction);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  shown_ = true;
  std::cerr << fmt::format("\r{}: {:3d}%", label_, percent) << std::flush;
}

void ProgressLine::done() {
  if (shown_) std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); },
      "", "NONEMPTY");
}

CLI::Validator seed_text() {
  return CLI::Validator(
      [](std::string& s) {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size())
          return fmt::format("'{}' is not a whole number in [0, 18446744073709551615]", s);
        return std::string();
      },
      "", "SEED");
}

void add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& what) {
  app.add_option("--seed", seed, "seed of " + what + " (0 .. 2^64-1)")
      ->check(seed_text())
      ->capture_default_str();
}

Vec parse_state(const std::string& text, const Model& m, const std::string& what) {
  const auto v = parse_double_list(text, what);
  if (static_cast<int>(v.size()) != m.dim())
    throw InputError(fmt::format("{} has {} values; model '{}' has {} state variables ({})", what,
                                 v.size(), m.name(), m.dim(), fmt::join(m.state_names(), ",")));
  return Eigen::Map<const Vec>(v.data(), m.dim());
}

report::Metadata metadata(const Invocation& inv, const std::vector<ModelCase>& cases) {
  report::Metadata meta;
  meta.command = inv.command_line;
  for (const auto& c : cases) {
    report::SetParameters s;
    s.set = c.label;
    for (const auto& name : c.model->parameter_names())
      s.values.emplace_back(name, c.model->parameter(name));
    meta.parameters.push_back(std::move(s));
  }
  return meta;
}

// Start of an equilibrium branch: the given state, else the least unstable
// equilibrium the seeded search finds (ties: the first class).
Vec equilibrium_start(const Model& m, const std::string& x0) {
  if (!x0.empty()) return parse_state(x0, m, "--x0");
  const auto res = find_equilibria(m, equilibrium_seeds(m, 200, 1));
  if (res.equilibria.empty())
    throw NumericalError("no equilibrium found from 200 seeds; give a start with --x0");
  const FoundEquilibrium* best = &res.equilibria.front();
  for (const auto& e : res.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  std::cerr << fmt::format("starting from equilibrium class {} ({}, {} unstable eigenvalues)\n",
                           best->symmetry_class, stability_name(best->spectrum.stability),
                           best->spectrum.unstable);
  return best->x;
}

}  // namespace stsp::cli
