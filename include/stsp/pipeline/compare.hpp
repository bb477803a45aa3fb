#pragma once
// What the body does to the network's rhythm: the isolated network's targets
// next to the robot's, suspended in air and on the ground, each as a period
// and one cycle of the three targets, the robots' cycles matched against the
// isolated one up to a cyclic shift. The isolated cycle is found once more by
// shooting, with its own check (the trivial multiplier's distance from 1).
#include <optional>
#include <string>
#include <vector>

#include "stsp/model/stsp_network.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/robot/summary.hpp"
#include "stsp/signal/waveform.hpp"

namespace stsp {

// The oscillation of a robot's targets over the samples of `track` from time
// `from` on.
signal::Oscillation track_oscillation(const robot::Track& track, double from);

struct ComparedSystem {
  std::string system;   // isolated, robot-air or robot-ground
  std::string failure;  // non-empty: the run failed (NumericalError's message), nothing else set
  signal::Oscillation oscillation;
  double period_ratio = 0;  // period / the isolated network's (NaN without either)
  // Against the isolated cycle, when both have one (the isolated network
  // against itself as well: the reference of the columns).
  std::optional<signal::WaveformMatch> match;
};

struct EmbodimentComparison {
  std::vector<ComparedSystem> systems;  // isolated, robot-air, robot-ground
  AttractorResult cycle;                // the isolated network by shooting
  int failed = 0;                       // robot runs that failed
};

// `air`, `ground`: the worlds of the two robots (one robot each, driven by
// p); every series is sampled every `sample` on [transient, t_end]. The
// isolated network's failures throw NumericalError; the robots' are kept.
EmbodimentComparison compare_embodiment(const StspParameters& p, const robot::WorldConfig& air,
                                        const robot::WorldConfig& ground, double transient,
                                        double t_end, double sample);

}  // namespace stsp
