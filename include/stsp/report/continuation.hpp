#pragma once
// Records of `stsp continue`: one per branch point (equilibria or cycles),
// special points marked in the `type` column, and their summary lines.
#include <string>
#include <vector>

#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

// special_only: only end points and special points.
std::vector<Record> equilibrium_branch_records(const Model& m, const EquilibriumBranch& br,
                                               bool special_only);
std::vector<Record> cycle_branch_records(const Model& m, const CycleBranch& br, bool special_only);

// The summary for stderr: the point count, the status and one line per
// special point with its location check.
std::string equilibrium_branch_summary(const EquilibriumBranch& br);
std::string cycle_branch_summary(const CycleBranch& br);

}  // namespace stsp::report
