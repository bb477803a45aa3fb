#pragma once
// Phase diagrams of the isolated STSP network: every point of a 2-D grid of
// two named parameters classified as equilibrium / limit cycle (period,
// leading nontrivial Floquet multiplier, symmetry) / torus / chaos / unresolved
// / failed, for the scan machinery of stsp/scan.hpp. A point whose transient
// finds no periodic return is classified by its Lyapunov spectrum
// (stsp/lyapunov.hpp): torus or chaos by the spectrum's verdict, otherwise it
// stays unresolved with the spectrum in the reason.
//
// Modes:
//  - continuation (the paper's method): along each grid line every point
//    starts from its neighbour's attractor; a cycle is re-shot from the
//    neighbour's orbit and kept while its Floquet multipliers say stable, an
//    equilibrium is re-Newtoned and kept while stable; once stability is
//    lost a transient run from the old state finds the new attractor.
//  - independent: every point from the same default start, plus `starts - 1`
//    random starts seeded by the grid index (multistability census).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stsp/orbit/attractor.hpp"
#include "stsp/scan/engine.hpp"
#include "stsp/model/stsp_network.hpp"

namespace stsp {

struct PhaseScanOptions {
  std::string mode = "continuation";  // or "independent"
  OrbitOptions orbit = default_orbit_options();
  int starts = 1;                     // independent mode: starts per point
  std::uint64_t seed = 1;
  int character_samples = 120;        // per period, for the symmetry class
  // Averaging time [s] of the Lyapunov spectrum that classifies aperiodic
  // points (0: off, they stay unresolved).
  double lyapunov_duration = 200.0;
  void validate() const;
  // Every option that changes a row, as text for the scan header.
  std::string describe() const;
  static OrbitOptions default_orbit_options();
};

// What one grid point reached. Fields that do not apply stay NaN / empty.
struct PhasePoint {
  double outer = 0, inner = 0;   // the point's values of the two axes
  std::string kind;              // cycle, equilibrium, torus, chaos, unresolved, failed
  std::string source;            // "transient" or "continued" (from the neighbour)
  std::optional<Stability> stability;
  // Cycle.
  double period = NAN;
  double lead_abs = NAN, lead_arg = NAN;  // leading nontrivial Floquet multiplier
  std::string lead_kind;
  double trivial_distance = NAN;          // |mu_trivial - 1|
  std::string symmetry, peak_order;
  double amplitude = NAN;                 // largest half peak-to-peak of a unit's x
  // Equilibrium.
  std::string eq_symmetry;
  double eq_max_re = NAN;                 // real part of the leading eigenvalue
  std::optional<int> attractors;          // independent mode with starts > 1
  std::string note;                       // failure, lost continuation, Lyapunov verdict
};

class PhaseScan {
 public:
  // outer: the axis of grid lines (constant along a line); inner: the axis
  // continuation runs along. Both name StspParameters fields.
  PhaseScan(StspParameters base, ScanAxis outer, ScanAxis inner, PhaseScanOptions opts);
  const ScanAxis& outer() const { return outer_; }
  const ScanAxis& inner() const { return inner_; }
  std::string definition() const;
  int lines() const { return outer_.count; }
  int line_length() const { return inner_.count; }
  // Thread-safe: no state shared between calls.
  std::vector<PhasePoint> line(int l) const;

 private:
  StspParameters base_;
  ScanAxis outer_, inner_;
  PhaseScanOptions o_;
};

}  // namespace stsp
