#pragma once
// The record of `stsp analyse`: one row per parameter set with every stage's
// result side by side.
#include <optional>
#include <string>

#include "stsp/model/presets.hpp"
#include "stsp/pipeline/analyse.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

// stsp_params and preset: given for the STSP network (their columns stay
// empty otherwise).
Record set_analysis_record(const std::string& set, const StspParameters* stsp_params,
                           const std::optional<Preset>& preset, const SetAnalysis& a);

}  // namespace stsp::report
