#pragma once
// The options of `stsp lyapunov`.
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "stsp/lyapunov/spectrum.hpp"

namespace stsp::cli {

struct LyapunovCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  LyapunovOptions lyap;
  ProgressOptions progress;
  std::string x0, running, error_control = error_control_name(LyapunovOptions{}.error_control);
  bool floquet = false;
  std::optional<double> running_every;  // default: duration / 100
};

void add_lyapunov_options(CLI::App& sub, LyapunovCliOptions& o);

}  // namespace stsp::cli
