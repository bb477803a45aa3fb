#pragma once
// The largest problems the toolkit accepts, in one place. Each is checked
// before any work starts and refused with an InputError naming the value and
// the limit, so a typo (--dt 1e-300, --t-end 1e12) is one line instead of an
// exhausted memory or a run that never ends. The numbers are argued from a
// machine with a few GB of memory and from the measured cost of the work:
//
//  - kMaxNeurons: the network's state is 3N numbers and its structured paths
//    (J v, the exact O(N) solve of I - gamma J that preconditions CVODE's
//    Krylov solver) cost O(N) a step: N = 1e5 is 2.4 MB a state and, measured,
//    about 20 ms a step. What is dense in N (a dense Jacobian, an orbit's
//    monodromy, a full Lyapunov spectrum) is refused or bounded on its own
//    (dense Jacobians above dimension 16000, series by kMaxSeriesValues).
//  - kMaxSeriesValues: numbers of a time series held in memory (samples times
//    the state's dimension plus time): 5e8 doubles are 4 GB; for the
//    3-neuron network (9 states) that is 5e7 samples.
//  - kMaxTrackSamples: samples of the robot's tracks, over all robots (19
//    numbers each: time, path, position, sliders, network; measured 275
//    bytes a sample with the vectors' growth, C1 2000 s: 67 MB), so 1e7 are
//    about 3 GB; 1e5 s at the default 0.01 s.
//  - kMaxPhysicsSteps: ODE world steps of one robot run; a step of one
//    sphere robot costs about 15 us (C1, 2000 s at 1 ms: 32 s), so 1e9 steps
//    are about 4 hours (1e6 s at the default 1 ms).
//  - kMaxLyapunovSeconds: simulated time of one Lyapunov average; the full
//    spectrum of the 3-neuron network costs about 1.5 ms of computing per
//    simulated second (C1, 1120 s: 1.6 s), so 1e6 s is about 25 minutes per
//    set, and the standard error falls only as 1/sqrt(duration).
//  - kMaxScanPoints: grid points of one scan (the grid index is a 32-bit
//    integer and a point takes 10 ms or more: 1e7 points are days of cores).
#include <string>

namespace stsp::limits {

inline constexpr int kMaxNeurons = 100'000;
inline constexpr double kMaxSeriesValues = 5e8;
inline constexpr double kMaxTrackSamples = 1e7;
inline constexpr double kMaxPhysicsSteps = 1e9;
inline constexpr double kMaxLyapunovSeconds = 1e6;
inline constexpr double kMaxScanPoints = 1e7;

// Throws InputError "<what> gives <count> <unit>; the limit is <limit>
// (<hint>)" unless count <= limit. Counts are doubles so that a count too
// large for any integer type is still compared, never overflowed.
void check_limit(double count, double limit, const std::string& what, const std::string& unit,
                 const std::string& hint);

}  // namespace stsp::limits
