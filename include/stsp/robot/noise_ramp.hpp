#pragma once
// How much sensor noise an embodied mode survives: a run from the start
// (level 0, at the configuration's sigma) reaches a mode; then sigma takes
// the ramp's values in turn, each level continuing the complete final state
// of the one before (stsp/robot/continuation.hpp's stages) and classified
// over its measure window.
#include <optional>
#include <vector>

#include "stsp/robot/continuation.hpp"

namespace stsp::robot {

struct NoiseRampOptions {
  StageOptions start;          // level 0
  StageOptions level;          // every further level
  std::vector<double> sigmas;  // the ramp's sigma, in order (>= 0)
};

struct NoiseLevel {
  double sigma = 0;
  StageResult result;
};

struct NoiseRampResult {
  // Level 0, then the ramp's levels up to and including the first that
  // failed (none after a failed level 0).
  std::vector<NoiseLevel> levels;
  // The first level (>= 1) that failed or reached a mode other than level
  // 0's (same_mode); nullopt when none did or level 0 failed.
  std::optional<std::size_t> lost;
  // The largest sigma before `lost` (every level's when nothing was lost).
  double kept_up_to = 0;
};

// Runs the ramp on `config` (one robot) from `from` (nullptr: the
// configuration's start). From level 1 on, the sensor noise is the stream of
// a fresh World of `config`, whatever the start's generator was, so runs
// from one saved state differ by seed. Throws InputError for bad options or
// a snapshot that does not fit; a numerical failure ends the ramp at its level.
NoiseRampResult noise_ramp(const WorldConfig& config, const WorldSnapshot* from,
                           const NoiseRampOptions& options);

}  // namespace stsp::robot
