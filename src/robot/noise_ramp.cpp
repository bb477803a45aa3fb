#include "stsp/robot/noise_ramp.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/robot/starts.hpp"

namespace stsp::robot {

NoiseRampResult noise_ramp(const WorldConfig& config, const WorldSnapshot* from,
                           const NoiseRampOptions& o) {
  if (config.robots.size() != 1)
    throw InputError(fmt::format("a noise ramp follows one robot, not {}", config.robots.size()));
  for (double s : o.sigmas)
    if (!(std::isfinite(s) && s >= 0))
      throw InputError(fmt::format("noise sigma {} must be >= 0", s));
  NoiseRampResult out;
  const double base = config.robots.front().noise_sigma;
  out.kept_up_to = base;
  out.levels.push_back({base, run_stage(config, from, o.start)});
  if (!out.levels.front().result.failure.empty()) return out;
  WorldSnapshot state = out.levels.front().result.end;
  state.robots.front().noise_state = World(config).snapshot().robots.front().noise_state;
  for (double sigma : o.sigmas) {
    WorldConfig ck = config;
    ck.robots.front().noise_sigma = sigma;
    StageResult r = run_stage(ck, &state, o.level);
    const bool failed = !r.failure.empty();
    if (!out.lost && (failed || !same_mode(r.mode, out.levels.front().result.mode)))
      out.lost = out.levels.size();
    if (!out.lost) out.kept_up_to = sigma;
    if (!failed) state = r.end;
    out.levels.push_back({sigma, std::move(r)});
    if (failed) break;
  }
  return out;
}

}  // namespace stsp::robot
