#pragma once
// --preset, --model, --set name=value and their shorthands: the systems a
// command runs on, the same in every subcommand.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/report/record.hpp"

namespace stsp::cli {

// The command line as typed, for the metadata of JSON output.
struct Invocation {
  std::string command_line;
};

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
  std::optional<double> w0, z0, umax;  // shorthands of --set w0=..., z0=..., umax=...
  std::vector<std::string> set;        // name=value for any model parameter (--set)

  // allow_many: whether --preset all / a list is accepted.
  void add_to(CLI::App& app, bool allow_many);
  std::vector<ModelCase> resolve(bool allow_many) const;
};

// The metadata block of JSON output: the command line and each set's parameters.
report::Metadata metadata(const Invocation& inv, const std::vector<ModelCase>& cases);

// Start of an equilibrium branch: the state parsed from x0 (option --x0), or
// when it is empty the least unstable equilibrium the seeded search finds
// (ties: the first class), announced on stderr.
Vec equilibrium_start(const Model& m, const std::string& x0);

}  // namespace stsp::cli
