#pragma once
// Records of `stsp curve`: one per point of a two-parameter curve of
// bifurcation points (of equilibria or of cycles), codimension-two points marked in the `type` column,
// and the summary lines with each located point's check.
#include <string>
#include <vector>

#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

// special_only: only end points and codimension-two points.
std::vector<Record> curve_records(const Model& m, const BifurcationCurve& cv, bool special_only);
std::string curve_summary(const BifurcationCurve& cv);

// A curve of LPC or PD points of cycles: every row carries its check, the
// distance of the critical multiplier(s) from the condition and the bound it
// is held to.
std::vector<Record> cycle_curve_records(const Model& m, const CycleCurve& cv, bool special_only);
std::string cycle_curve_summary(const CycleCurve& cv);

}  // namespace stsp::report
