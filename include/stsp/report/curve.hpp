#pragma once
// Records of `stsp curve`: one per point of a two-parameter curve of
// bifurcation points, codimension-two points marked in the `type` column,
// and the summary lines with each located point's check.
#include <string>
#include <vector>

#include "stsp/continuation/curve.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

// special_only: only end points and codimension-two points.
std::vector<Record> curve_records(const Model& m, const BifurcationCurve& cv, bool special_only);
std::string curve_summary(const BifurcationCurve& cv);

}  // namespace stsp::report
