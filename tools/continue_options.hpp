#pragma once
// The options of `stsp continue` and the continuation options they give.
#include <cmath>
#include <fmt/format.h>
#include <initializer_list>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/record.hpp"

namespace stsp::cli {

struct ContinueCliOptions {
  ModelOptions model;
  OutputOptions output;
  ProgressOptions progress;
  std::string parameter;
  double to = 0;
  std::string branch = "cycle";
  int intervals = 60, degree = 4;
  double max_period = 0;
  double mesh_tolerance = 1e-9;
  std::vector<double> at;
  std::string x0;
  double ds = 0, ds_max = 0;
  int max_points = 5000;
  bool special_only = false;
  bool full_period = false;
  int from_hopf = 0;        // start the cycle branch at this Hopf point (from 1)
  double hopf_to = NAN;     // ... of the equilibrium branch continued to this value
  int switch_at = 0;        // follow the branch crossing at this special point (from 1)
  int direction = 1;        // side of the switched branch
};

void add_continue_options(CLI::App& sub, ContinueCliOptions& o);
// Every option checked, the range against the model (`m`: the model continued).
ContinuationOptions continuation_options(const ContinueCliOptions& o, const Model& m);
CycleContinuationOptions cycle_options(const ContinueCliOptions& o, const ContinuationOptions& co);

// The cycle branch of --branch cycle: written, summarised on stderr.
void run_cycle_continue(const ContinueCliOptions& o, const Model& m, const ContinuationOptions& co,
                        const report::Metadata& meta);

}  // namespace stsp::cli
