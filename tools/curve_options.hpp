#pragma once
// The options of `stsp curve`, their checks, and the cycle half of the
// command (curves of LPC, PD and NS points from a cycle branch).
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/report/record.hpp"

namespace stsp::cli {

struct CurveCliOptions {
  ModelOptions model;
  OutputOptions output;
  ProgressOptions progress;
  std::string type, start, vary, branch, x0;
  double to = 0, start_to = 0, ds = 0, ds_max = 0;
  int index = 1, max_points = 2000;
  int switch_at = 0, direction = 1;  // cycle: switch at the K-th PD or BPC first
  std::vector<double> at;
  bool special_only = false;
};

void add_curve_options(CLI::App& sub, CurveCliOptions& o);

// "equilibrium" (H, LP) or "cycle" (LPC, PD, NS): --branch, or the one --type
// belongs to; throws InputError for a type the branch has no curves of.
std::string curve_branch(const CurveCliOptions& o);

// Every option checked against the model m (parameter names, the range of
// both parameters): the curve's options and the one-parameter branch's.
CurveOptions curve_options(const CurveCliOptions& o, const Model& m);
ContinuationOptions start_branch_options(const CurveCliOptions& o, const Model& m);

// --branch cycle: the cycle branch from the attractor of --x0 (or the
// default start) in --start (switched at its --switch-th PD or BPC if
// asked), its --index-th point of --type followed in --vary; written,
// summarised on stderr.
void run_cycle_curve(const CurveCliOptions& o, const Model& m, CurveOptions co,
                     ContinuationOptions bo, const report::Metadata& meta);

}  // namespace stsp::cli
