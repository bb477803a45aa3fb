#pragma once
// What a periodic orbit looks like: means, amplitudes, peak order and the
// permutation symmetries (with time shifts) it keeps.
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct SymmetryElement {
  std::vector<int> permutation;     // unit i maps to permutation[i]
  int shift = 0, order = 1;         // time shift shift/order * T
  double deviation = 0;             // max scaled |x_{σ(i)}(t) - x_i(t + τ)|
  std::string label() const;        // "(1 2 3)+T/3", "(2 3)"
};

struct OrbitCharacter {
  double period = 0;
  std::vector<std::string> names;   // the variables described below
  Vec mean, amplitude;              // amplitude = (max - min) / 2 over one period
  Vec peak_phase;                   // phase in [0, 1) of each maximum, from x_0
  std::vector<int> peak_order;      // units by time of their maximum, from unit 0's
  std::vector<SymmetryElement> symmetries;  // surviving non-identity elements
  bool rotating_wave = false;       // an N-cycle with shift T/N survives (N = units)
  double rotating_wave_deviation = 0;  // smallest deviation among N-cycles at k T/N
  std::string symmetry;             // summary: "rotating wave Z3", "(2 3)", "none", "n/a"
  // k > 1 when the sampled "period" is k traversals of a cycle of period T/k
  // (x(T/k) = x(0) within the symmetry tolerance; k <= 12 on the grid).
  int traversals = 1;
  Trajectory samples;               // one period, samples + 1 points, t from 0 to T
};

// Samples one period from x0 (samples must be a multiple of 12 so every
// shift k T/N of N <= 4 units falls on the grid) and classifies it. Units are
// the model's units(); a model without units describes every variable and has
// symmetry "n/a". symmetry_tolerance bounds the scaled deviation.
OrbitCharacter characterise_orbit(const Model& m, ConstVecRef x0, double period,
                                  const IntegratorOptions& opts, int samples = 1200,
                                  double symmetry_tolerance = 1e-5);

// The integrator that samples an orbit found by shooting: Dopri5 at the
// shooting's tolerances (several times cheaper than BDF for it, and the
// samples only classify the orbit; shooting's rkf78 pays a step for every
// state between its steps).
IntegratorOptions sampling_integrator(IntegratorOptions shooting);

// Units in peak order, 1-based and joined by '-', e.g. "1-3-2".
std::string peak_order_text(const std::vector<int>& order);

}  // namespace stsp
