#pragma once
// Records of `stsp scan`: one per grid point of the isolated network's phase
// diagram.
#include <string>
#include <vector>

#include "stsp/report/record.hpp"
#include "stsp/scan/phase_scan.hpp"

namespace stsp::report {

// The axes' columns are named after their parameters (e.g. w0, z0).
Record phase_point_record(const PhaseScan& scan, const PhasePoint& p);
std::vector<std::string> phase_scan_columns(const PhaseScan& scan);
// The columns of a point's record that hold text; the others hold a number
// or nothing (the scan's row check relies on it).
std::vector<std::string> phase_scan_text_columns();

}  // namespace stsp::report
