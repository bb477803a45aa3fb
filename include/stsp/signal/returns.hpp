#pragma once
// The return map of a sampled trajectory at a Poincaré section, and what its
// points say about the motion: one point (periodic, possibly after k
// returns), an invariant closed curve on which the map only rotates (a
// torus), or a cloud that the map stretches (chaos).
#include <vector>

namespace stsp::signal {

struct SectionReturns {
  int coordinate = -1;           // the state component that defines the section
  double level = 0;              // its mid-range: the section is x_c = level, upwards
  std::vector<double> t;         // crossing times [s]
  std::vector<std::vector<double>> state;  // the state at each crossing
  std::vector<double> scale;     // range of each component over the samples (1 if constant)
};

// Upward crossings of component `coordinate` through the middle of its range,
// re-armed only after it has fallen 10 % of the range below (so that ripples
// do not count). The crossing time and the whole state there come from the
// cubic through the four samples around it, so that for samples spaced h
// over a period T the error is of order (2 pi h / T)^4 of the orbit's size.
// `states` holds one state (all of the same size) per time in `t`.
SectionReturns section_returns(const std::vector<double>& t,
                               const std::vector<std::vector<double>>& states, int coordinate);

struct ReturnStatistics {
  int returns = 0;
  // The smallest k in 1..max_k with spread_k < tolerance (0: none): a
  // periodic motion that crosses the section k times per period.
  int period_returns = 0;
  // Median distance |P_{n+k} - P_n| of returns k apart, each component
  // divided by its range; `spread` is the smallest over k.
  std::vector<double> spread_k;
  double spread = 0;
  int best_k = 0;  // where the smallest spread is
  // Mean log of |f(P) - f(Q)| / |P - Q| for each return P and its nearest
  // other return Q (not its neighbour in time), f the return map: near 0 on
  // an invariant curve (the map rotates it), e^{lambda T} on a chaotic set.
  double stretch = 0;
  double period = 0;  // mean time of period_returns returns [s] (0 if not periodic)
};

// Needs at least max_k + 8 returns for a periodicity verdict (fewer: all
// spreads are NaN and period_returns is 0).
ReturnStatistics return_statistics(const SectionReturns& r, double tolerance, int max_k = 6);

}  // namespace stsp::signal
