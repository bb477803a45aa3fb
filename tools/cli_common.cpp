#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <iostream>

#include "stsp/core/error.hpp"
#include "stsp/report/continuation.hpp"
#include "stsp/io/parse.hpp"

namespace stsp::cli {

void IntegratorCliOptions::add_to(CLI::App& app, double default_rtol, double default_atol) {
  rtol = default_rtol;
  atol = default_atol;
  app.add_option("--integrator", method,
                 "bdf, adams (CVODE), dopri5, rosenbrock4, rkf78 (Boost.Odeint; rkf78: no "
                 "interpolant, a step for every state between its steps)")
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
  report::write_records(out.stream(), o.resolve_format(), o.precision, rows, meta);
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

CycleBranch switched_branch(const Model& m, const CycleBranch& br, int k,
                            const std::string& parameter, const CycleContinuationOptions& cc,
                            int direction) {
  std::cerr << report::cycle_branch_summary(br);
  const auto& sp = nth_special(br.special, k, {"PD", "BPC"}, "PD or BPC point");
  std::cerr << fmt::format("switching at the {} at {} = {:.12g}\n", sp.type, parameter,
                           sp.point.p);
  return continue_cycle_from_special(m, sp, cc, direction);
}

}  // namespace stsp::cli
