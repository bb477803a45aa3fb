#pragma once
// Periodic orbits of large networks without forming the monodromy: Newton on
// the single-shooting residual with the Newton system solved by GMRES on
// monodromy-vector products, and the leading Floquet multipliers by Arnoldi
// iteration on the same products. One product M v is one integration of the
// state with one tangent column (Model::rhs_tangent, O(N) per step on the
// network), so a period costs O(N) where the dense path (shooting.hpp:
// 3N tangent columns, dense Ceres and eigen-decompositions) costs
// O(N^2)..O(N^3).
//
// Why GMRES converges fast here: the network is dissipative, most
// multipliers lie near 0, so M - I is -I plus a matrix of low effective
// rank and Krylov spaces of a few tens of vectors resolve it.
#include <string>

#include "stsp/orbit/floquet.hpp"
#include "stsp/orbit/shooting.hpp"

namespace stsp {

// Which shooting the orbit code uses. Auto: dense below
// kMatrixFreeFromDim state components, matrix-free from there on.
enum class ShootingPath { Auto, Dense, MatrixFree };
std::string shooting_path_name(ShootingPath p);        // "auto", "dense", "matrix-free"
ShootingPath parse_shooting_path(const std::string& s);  // throws InputError
// Measured with bench_network's BM_NetworkOrbit/dense and /krylov.
inline constexpr int kMatrixFreeFromDim = 30;
// Auto resolved for a model of this dimension.
ShootingPath resolve_shooting_path(ShootingPath p, int dim);

struct KrylovOptions {
  int leading = 6;              // Floquet multipliers wanted (<= dim)
  int gmres_restart = 40;       // Krylov vectors before GMRES restarts
  int gmres_max_products = 400; // per Newton step
  // Arnoldi: Krylov dimension per cycle (0: max(2 leading + 10, 24), at
  // most dim, fixed), Krylov-Schur restarts, and the bound on each wanted Ritz pair's
  // residual |M y - mu y| (|y| = 1).
  int arnoldi_dim = 0;
  int arnoldi_restarts = 20;
  double eigen_tolerance = 1e-8;
  void validate(int dim) const;  // throws InputError naming the bad value
};

// Matrix-free counterpart of shoot(m, x0, period, o) (single shooting; the
// anchor is (x0, f(x0))). res.monodromy and res.monodromy_factors stay
// empty; res.iterations counts Newton steps, res.products the
// monodromy-vector products of all GMRES solves. Refuses o.segments > 1 and
// o.parameter (InputError).
ShootingResult shoot_matrix_free(const Model& m, ConstVecRef x0, double period,
                                 const ShootingOptions& o, const KrylovOptions& k);

// The k leading Floquet multipliers of the orbit through x0 (period T) by
// Arnoldi with Krylov-Schur restarts on M v (integrator as for shooting). multipliers and
// its companions have k entries, sorted by decreasing modulus; method
// "Arnoldi"; ritz_residual the largest |M y - mu y| of the k pairs;
// trivial_distance the check (the trivial multiplier must be among the k);
// flow_invariance |M f - f| / |f| from one more product. Throws
// NumericalError when the integration fails or the pairs do not converge.
FloquetResult leading_floquet(const Model& m, ConstVecRef x0, double period,
                              const IntegratorOptions& integrator, const KrylovOptions& k,
                              double marginal_band = 1e-6);

}  // namespace stsp
