#pragma once
// One equilibrium: the state Newton converged to (or why it did not), the
// spectrum of the Jacobian there and the state's permutation symmetry. The
// search, the attractor finder and the points of an equilibrium branch all
// hold this record.
#include <string>

#include "stsp/equilibria/newton.hpp"
#include "stsp/equilibria/spectrum.hpp"
#include "stsp/equilibria/symmetry.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

struct Equilibrium {
  bool converged = false;
  std::string message;    // "converged", or why Newton failed
  Vec x;
  double residual = 0;    // |f(x)|_inf
  int iterations = 0;     // Newton (or corrector) iterations
  Spectrum spectrum;      // of the Jacobian at x; empty unless converged
  SymmetryInfo symmetry;  // empty unless converged
};

// The record of a Newton result: when it converged, the spectrum at its x
// and the symmetry at symmetry_tol (see SymmetryInfo).
Equilibrium equilibrium_from(const Model& m, const NewtonResult& newton,
                             double symmetry_tol = 1e-8);

// Damped Newton from a guess to |f|_inf <= tolerance * (1 + |guess|_inf),
// then the record. A failed Newton is a record with converged false.
Equilibrium refine_equilibrium(const Model& m, ConstVecRef guess, double tolerance = 1e-10,
                               int max_iterations = 50);

}  // namespace stsp
