#pragma once
// The command-line vocabulary shared by every `stsp` subcommand: the model
// (--preset, --model, --set name=value, ...), the integrator, the output
// (--format, --output, --precision), --seed and --progress mean the same
// everywhere. Commands declare their own options, call the library and hand
// the result to the report layer (include/stsp/report/).
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/io/table.hpp"
#include "stsp/model/model.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/io/output_file.hpp"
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

struct IntegratorCliOptions {
  std::string method = "bdf";
  std::string linear_solver = "auto";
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

// Writes records (their columns: the union of the records' names) to `path`
// ("" or "-": standard output) in the chosen format, atomically.
void write_records(const OutputOptions& o, const std::string& path,
                   const std::vector<report::Record>& rows, const report::Metadata& meta);
// The same into a file opened before the work (so a bad path fails first);
// commits it.
void write_records(const OutputOptions& o, OutputFile& out, const std::vector<report::Record>& rows,
                   const report::Metadata& meta);

// --progress auto|always|never: a progress line on stderr (auto: only when
// stderr is a terminal).
struct ProgressOptions {
  std::string mode = "auto";
  void add_to(CLI::App& app);
  bool enabled() const;  // validates the mode
};

// A one-line progress display on stderr, erased by done().
class ProgressLine {
 public:
  ProgressLine(bool enabled, std::string label) : enabled_(enabled), label_(std::move(label)) {}
  ~ProgressLine() { done(); }
  void update(double fraction);
  std::function<void(double)> callback() {
    return [this](double f) { update(f); };
  }
  void done();

 private:
  bool enabled_, shown_ = false;
  std::string label_;
  int last_percent_ = -1;
};

// Validators for options whose text has a form: not empty (a state, a
// preset, a path); a seed, a whole number in [0, 2^64 - 1].
CLI::Validator non_empty();
CLI::Validator seed_text();

// --seed: one name for every seeded draw.
void add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& what);

// The name=value pairs of --set, in the order given; names are not checked.
std::vector<std::pair<std::string, double>> parse_sets(const std::vector<std::string>& set);

// Parses "x1,x2,..." into a state of the model, naming the bad entry.
Vec parse_state(const std::string& text, const Model& m, const std::string& what);

// Start of an equilibrium branch: the state parsed from x0 (option --x0), or
// when it is empty the least unstable equilibrium the seeded search finds
// (ties: the first class), announced on stderr.
Vec equilibrium_start(const Model& m, const std::string& x0);

// The metadata block of JSON output: the command line and each set's parameters.
report::Metadata metadata(const Invocation& inv, const std::vector<ModelCase>& cases);

// Registration functions, one per subcommand file.
void register_simulate(CLI::App& root, const Invocation& inv);
void register_analyse(CLI::App& root, const Invocation& inv);
void register_orbit(CLI::App& root, const Invocation& inv);
void register_equilibria(CLI::App& root, const Invocation& inv);
void register_continue(CLI::App& root, const Invocation& inv);
void register_curve(CLI::App& root, const Invocation& inv);
void register_scan(CLI::App& root, const Invocation& inv);
void register_robot_scan(CLI::App& root, const Invocation& inv);
void register_robot(CLI::App& root, const Invocation& inv);
void register_lyapunov(CLI::App& root, const Invocation& inv);
void register_columns(CLI::App& root, const Invocation& inv);

}  // namespace stsp::cli
