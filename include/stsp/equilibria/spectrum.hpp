#pragma once
// The spectrum of a Jacobian at an equilibrium and the verdict it gives.
#include "stsp/core/stability.hpp"
#include "stsp/model/model.hpp"

namespace stsp {

using CVec = Eigen::VectorXcd;

struct Spectrum {
  CVec eigenvalues;          // sorted by decreasing real part, ties by imaginary part
  int unstable = 0;          // eigenvalues with Re > tolerance
  int unstable_complex = 0;  // of which non-real (counted individually)
  Stability stability = Stability::Marginal;
};

// Inputs: J (n x n), rel_tol: |Re λ| <= rel_tol * max(1, spectral radius)
// counts as zero. Unstable when any Re λ is above it, marginal when none is
// above but one is within it, stable otherwise. Throws NumericalError when
// the eigenvalue iteration fails.
Spectrum analyse_spectrum(const Mat& J, double rel_tol = 1e-9);

}  // namespace stsp
