#pragma once
// The paper's named parameter sets, read from data/presets.csv.
#include <filesystem>
#include <string>
#include <vector>

#include "stsp/model/stsp_network.hpp"

namespace stsp {

struct Preset {
  std::string name;
  double umax = 1, w0 = 0, z0 = 0;
  std::string ground_mode;   // the paper's mode name for the robot on the ground
  std::string description;
  // The preset applied on top of `base` (other constants untouched).
  StspParameters apply(StspParameters base = {}) const;
};

// presets.csv in the data directory (stsp/core/data.hpp).
std::filesystem::path default_presets_path();

// Throws InputError naming file, line and field on any malformed entry.
std::vector<Preset> load_presets(const std::filesystem::path& path = default_presets_path());
// The same from the table's text; `source` names it in error messages.
std::vector<Preset> parse_presets(const std::string& text, const std::string& source);

// "all" selects every preset; otherwise a comma-separated list of names.
// Throws InputError naming an unknown preset and listing the known ones.
std::vector<Preset> select_presets(const std::vector<Preset>& all, const std::string& selection);

}  // namespace stsp
