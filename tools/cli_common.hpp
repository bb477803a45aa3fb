#pragma once
// The command-line vocabulary shared by every `stsp` subcommand: the model
// (--preset, --model, --set name=value, ...), the integrator, the output
// (--format, --output, --precision), --seed and --progress mean the same
// everywhere. Commands declare their own options, call the library and hand
// the result to the report layer (include/stsp/report/).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "cli_model.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/special_points.hpp"
#include "stsp/integrate/integrator.hpp"
#include "stsp/io/table.hpp"
#include "stsp/io/output_file.hpp"
#include "stsp/io/progress.hpp"
#include "stsp/report/record.hpp"

namespace stsp::cli {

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

// Validators for options whose text has a form: not empty (a state, a
// preset, a path); a seed, a whole number in [0, 2^64 - 1].
CLI::Validator non_empty();
CLI::Validator seed_text();

// --seed: one name for every seeded draw.
void add_seed_option(CLI::App& app, std::uint64_t& seed, const std::string& what);

// Parses "x1,x2,..." into a state of the model, naming the bad entry.
Vec parse_state(const std::string& text, const Model& m, const std::string& what);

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

// --switch K of `continue` and `curve`: the cycle branch switched at the
// K-th PD or BPC of br (whose summary goes to stderr first), continued in
// `parameter` on the side `direction`.
CycleBranch switched_branch(const Model& m, const CycleBranch& br, int k,
                            const std::string& parameter, const CycleContinuationOptions& cc,
                            int direction);

}  // namespace stsp::cli
