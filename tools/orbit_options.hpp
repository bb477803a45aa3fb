#pragma once
// The options of `stsp orbit` and the orbit code's options they give.
#include <string>

#include "cli_common.hpp"
#include "stsp/orbit/attractor.hpp"

namespace stsp::cli {

struct OrbitCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;  // the shooting integrator
  OutputOptions output;
  ProgressOptions progress;
  std::string x0, orbit_file, shooting = "auto";
  int leading = 6;
  int segments = 1, max_iterations = 40, samples = 1200, starts = 0;
  double tolerance = 1e-9, transient_rtol = 1e-9, t_max = 2000.0, max_period_change = 0.5;
  std::uint64_t seed = 1;
  bool multipliers = false;
};

void add_orbit_options(CLI::App& sub, OrbitCliOptions& o);
// Checked (OrbitOptions::validate).
OrbitOptions orbit_options(const OrbitCliOptions& o);

}  // namespace stsp::cli
