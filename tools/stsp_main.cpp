// `stsp`: one binary, one subcommand per analysis. Every failure ends in one
// line on stderr and a non-zero status: 2 bad input, 3 numerical failure.
#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/version.hpp"

int main(int argc, char** argv) {
  // Ceres logs a failed residual evaluation through glog; the toolkit reports
  // every failure itself, in one line, so glog keeps only fatal messages.
  FLAGS_minloglevel = google::GLOG_FATAL;
  stsp::cli::Invocation inv;
  inv.command_line = "stsp";
  for (int i = 1; i < argc; ++i) inv.command_line += std::string(" ") + argv[i];

  CLI::App app{"stsp: dynamics of small STSP neural controllers, isolated and embodied"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  app.set_version_flag("--version", [] {
    return "stsp " + stsp::version() + "\n" + stsp::library_versions();
  });
  stsp::cli::register_simulate(app, inv);
  stsp::cli::register_analyse(app, inv);
  stsp::cli::register_orbit(app, inv);
  stsp::cli::register_equilibria(app, inv);
  stsp::cli::register_continue(app, inv);
  stsp::cli::register_curve(app, inv);
  stsp::cli::register_robot(app, inv);
  stsp::cli::register_scan(app, inv);
  stsp::cli::register_robot_scan(app, inv);
  stsp::cli::register_lyapunov(app, inv);
  stsp::cli::register_columns(app, inv);
  try {
    // CLI11 would only say that a subcommand is required.
    if (argc > 1 && argv[1][0] != '-') {
      const std::string word = argv[1];
      std::vector<std::string> known;
      for (const auto* s : app.get_subcommands({})) known.push_back(s->get_name());
      if (std::find(known.begin(), known.end(), word) == known.end())
        throw stsp::InputError("unknown subcommand '" + word + "' (known: " +
                               fmt::format("{}", fmt::join(known, ", ")) + ")");
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "stsp: error: " << e.what() << '\n';
    return 2;
  } catch (const stsp::InputError& e) {
    std::cerr << "stsp: error: " << e.what() << '\n';
    return 2;
  } catch (const stsp::NumericalError& e) {
    std::cerr << "stsp: numerical failure: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "stsp: internal error: " << e.what() << '\n';
    return 4;
  }
  return 0;
}
