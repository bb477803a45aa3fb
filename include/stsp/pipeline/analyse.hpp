#pragma once
// The main job: what the toolkit can say about one parameter set, from each
// stage of the pipeline in turn, each with its own check — a simulated run
// (crossing period, peak order; the same with static synapses), the Lyapunov
// spectrum, and the attractor reached from the default start by shooting.
#include <string>

#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/model.hpp"
#include "stsp/model/stsp_network.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/robot/starts.hpp"

namespace stsp {

// The embodied part: the sphere robot on open ground from the default start
// (and from `starts` random starts), and suspended in air, each run for
// t_end with the first `transient` discarded.
struct EmbodiedOptions {
  double t_end = 300.0;     // [s]; 0: no robot
  double transient = 60.0;  // [s]
  int starts = 0;           // random starts on the ground besides the default one
  std::uint64_t seed = 1;
  int threads = 1;
  void validate() const;
};

struct SetAnalysisOptions {
  IntegratorOptions integrator;  // the simulated run
  double transient = 30.0;       // [s] discarded before the window
  double window = 30.0;          // [s] analysed, sampled every 1 ms
  double lyapunov_duration = 200.0;  // [s] averaging time; 0: no spectrum
  EmbodiedOptions robot;
  void validate() const;         // throws InputError naming the bad option
};

// The robot next to the isolated network: its mode on the ground from the
// default start, the air-suspended robot's targets against the isolated
// cycle's (waveform correlation after the best shift, period ratio), and
// with starts, every distinct mode they reach.
struct EmbodiedAnalysis {
  bool done = false;
  std::string status;  // "ok", or why there is no result
  robot::SurveyRun ground;
  double air_correlation = NAN, air_period_ratio = NAN;
  std::vector<robot::SurveyRun> runs;  // the default start, then the random ones
  std::vector<robot::ModeGroup> modes;
  // "circle Z3 4.397 s 5/8; snake 2+1 1.628 s 2/8": the distinct modes.
  std::string modes_text() const;
};
EmbodiedAnalysis analyse_embodied(const StspParameters& p, const EmbodiedOptions& o);

// A sampled run from the default start: the crossing period of x_1 and the
// order of the units' maxima within the last full cycle.
struct SimulatedRun {
  double x_range = 0;      // max - min of x_1 over the window
  double period = NAN;     // NaN when x_1 does not oscillate
  double period_jitter = NAN;
  std::string peak_order;  // e.g. "1-3-2"; empty without a period
};
SimulatedRun simulated_run(const Model& m, double transient, double window,
                           const IntegratorOptions& io);

struct SetAnalysis {
  SimulatedRun run;
  // The STSP network with static synapses (u phi = 1): only its x_1 range.
  bool has_static = false;
  double static_x_range = 0;
  // The leading Lyapunov exponent with its error and the verdict; status
  // says why there is none ("skipped" or the failure).
  bool has_lyapunov = false;
  double lambda1 = NAN, lambda1_se = NAN;
  std::string verdict, lyapunov_status;
  AttractorResult attractor;  // from the default start, stsp orbit's defaults
  EmbodiedAnalysis robot;     // STSP network with three neurons only
};

// `stsp_params`: the STSP network's parameters when m is that network (for
// the static-synapse run), nullptr otherwise. The Lyapunov spectrum's and the
// attractor's failures are kept in their results; a failed simulated run
// throws NumericalError.
SetAnalysis analyse_set(const Model& m, const StspParameters* stsp_params,
                        const SetAnalysisOptions& o);

}  // namespace stsp
