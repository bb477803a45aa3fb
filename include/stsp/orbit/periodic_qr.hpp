#pragma once
// The eigenvalues of a product of matrices, each resolved relative to itself.
#include <vector>

#include "stsp/model/model.hpp"

namespace stsp {

// Eigenvalues of a product F_K ... F_1 without forming it: orthogonal
// iteration on the cyclic product (a periodic QR), so each eigenvalue is
// resolved relative to itself, not to the largest one. At convergence the
// change of basis over one pass, P = Q_start^T Q_end, is block diagonal
// (1 x 1 blocks for real multipliers, 2 x 2 rotations for complex pairs)
// and each block's eigenvalues are those of P_bb times the product of the
// factors' triangular blocks, accumulated in logarithms (no underflow).
struct PeriodicEigenvalues {
  Eigen::VectorXcd values;          // sorted by decreasing modulus (0 if it underflows)
  Vec log_modulus, argument;        // ln|lambda| (always finite) and arg lambda
  int factors = 0;                  // factors given
  int groups = 0;                   // after merging neighbours (each condition <~ 1e4)
  int passes = 0;                   // orthogonal-iteration passes over the period
  int max_block = 0;                // largest diagonal block of P: 1 or 2 when converged
  double residual = 0;              // largest |P_ij| below the diagonal outside the blocks
  bool converged = false;           // max_block <= 2
};
PeriodicEigenvalues periodic_eigenvalues(const std::vector<Mat>& factors, int max_passes = 60);

// Multiplier order: decreasing modulus; ties (conjugate pairs) by decreasing
// imaginary part, so the order does not depend on the eigen-solver's.
bool eigenvalue_before(double mod_a, double im_a, double mod_b, double im_b);

}  // namespace stsp
