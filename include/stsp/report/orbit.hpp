#pragma once
// Records of `stsp orbit`: one per attractor (cycle with shooting record,
// Floquet multipliers, character; equilibrium with its leading eigenvalue),
// and the samples of a cycle over one period.
#include <string>
#include <vector>

#include "stsp/orbit/attractor.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

struct AttractorRowId {
  std::string set;
  int attractor = 0;        // number within the set
  int reached = 1, tried = 1;  // starts that reached it / starts tried
};

// multipliers: also |mu|, arg mu and ln|mu| / T of every multiplier.
Record attractor_record(const Model& m, const AttractorRowId& id, const AttractorResult& a,
                        bool multipliers);

// The cycle of a census row sampled over one period (empty for non-cycles).
std::vector<Record> orbit_sample_records(const Model& m, const AttractorRowId& id,
                                         const AttractorResult& a);

// One line for a failed or unresolved single run: "C1: failed: <why> (residual r)".
std::string attractor_failure(const AttractorRowId& id, const AttractorResult& a);

}  // namespace stsp::report
