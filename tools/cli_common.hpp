#pragma once
// Options shared by every `stsp` subcommand, so that --preset, the model
// parameters, the integrator and the output mean the same everywhere.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/io/output_file.hpp"
#include "stsp/io/table.hpp"

namespace stsp::cli {

// One system to analyse: a preset of the STSP network or an explicit model.
struct ModelCase {
  std::string label;              // preset name, or the model name
  std::unique_ptr<Model> model;
  std::optional<Preset> preset;
  StspParameters params;          // meaningful when model->name() == "stsp"
};

struct ModelOptions {
  std::string preset;  // empty: explicit parameters
  std::string model = "stsp";
  std::string presets_file;
  int neurons = 3;
  bool static_synapses = false;
  std::optional<double> w0, z0, umax, gamma, a, tu, tphi, p, r;
  std::vector<std::string> params;  // name=value for any model parameter
  // Commands whose own --param names the continuation parameter register the
  // name=value list under another flag.
  std::string param_flag = "--param";

  // allow_many: whether --preset all / a list is accepted.
  void add_to(CLI::App& app, bool allow_many);
  std::vector<ModelCase> resolve(bool allow_many) const;
};

struct IntegratorCliOptions {
  std::string method = "bdf";
  double rtol = 1e-8, atol = 1e-10, max_step = 0.0;
  long max_steps = 10'000'000;
  void add_to(CLI::App& app, double default_rtol = 1e-8, double default_atol = 1e-10);
  IntegratorOptions resolve() const;  // validates
};

struct OutputOptions {
  std::string format = "table";
  std::string output;
  int precision = 10;
  void add_to(CLI::App& app, const std::string& default_format = "table");
  Format resolve_format() const;
};

// Parses "x1,x2,..." into a state of the model, naming the bad entry.
Vec parse_state(const std::string& text, const Model& m, const std::string& what);

// Registration functions, one per subcommand file.
void register_simulate(CLI::App& root);
void register_analyse(CLI::App& root);
void register_orbit(CLI::App& root);
void register_equilibria(CLI::App& root);
void register_continue(CLI::App& root);
void register_scan(CLI::App& root);
void register_robot(CLI::App& root);
void register_lyapunov(CLI::App& root);

}  // namespace stsp::cli
