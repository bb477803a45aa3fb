#pragma once
// Orthogonal collocation of periodic boundary-value problems
//   y'(τ) = G(y(τ), z),  τ ∈ [0, 1],  y(1) = W(z) y(0),
// with global unknowns z (the period, parameters, ...) and scalar side
// conditions (phase, normalisation, pseudo-arclength).
//
// On each mesh interval [τ_j, τ_j + h_j] the solution is the polynomial of
// degree s through the mesh value x_j whose derivative equals G at the s
// Gauss–Legendre points, i.e. one step of the s-stage Gauss Runge–Kutta
// method: the unknowns are x_j and the stage derivatives K_jk, with stage
// values X_jk = x_j + h_j Σ_l a_kl K_jl. The equations are
//   K_jk - G(X_jk, z) = 0            (s d per interval)
//   x_j + h_j Σ_k b_k K_jk - x_{j+1} = 0   (d per interval, x_N = W x_0).
// Newton's linear systems are condensed interval by interval (the stage
// derivatives eliminated with a dense LU of the s d x s d stage block), which
// leaves the cyclic chain x_{j+1} = P_j x_j + U_j dz + w_j; P_j is the
// derivative of one Gauss step, and the product of the P_j is the discrete
// monodromy, so the Floquet multipliers come from the P_j by a periodic QR.
// The chain and the side conditions are then solved by eliminating x_1 ..
// x_{N-1} in turn with Householder QR of the two-block column they appear
// in: orthogonal transformations, so the solve stays accurate however large
// the multipliers (the condensed monodromy is never formed).
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "stsp/model/model.hpp"

namespace stsp::detail {

// s-stage Gauss–Legendre tableau on [0, 1] with the Lagrange basis of its
// nodes, for evaluating the collocation polynomials anywhere.
struct GaussTableau {
  int s = 0;
  Vec c, b;   // nodes and weights
  Mat A;      // a(k, l) = ∫_0^{c_k} ℓ_l
  Vec lead;   // coefficient of θ^(s-1) in ℓ_l
  static const GaussTableau& get(int s);  // 1 <= s <= 7
  // beta_l(θ) = ∫_0^θ ℓ_l and ell_l(θ) = ℓ_l(θ).
  void basis(double theta, VecRef beta, VecRef ell) const;
};

// The right-hand side G(y, z), its wrap matrix W(z) and their derivatives.
class BvpField {
 public:
  virtual ~BvpField() = default;
  virtual int dim() const = 0;
  virtual int globals() const = 0;
  // Called before evaluations at a new z (e.g. sets a model parameter);
  // false when z is outside the valid domain.
  virtual bool prepare(ConstVecRef z) = 0;
  virtual void value(ConstVecRef y, VecRef G) = 0;
  // G, dG/dy (d x d) and dG/dz (d x nz).
  virtual void linear(ConstVecRef y, VecRef G, MatRef Gy, MatRef Gz) = 0;
  // y(1) = W y(0); dWy0 = d(W(z) y0)/dz (d x nz).
  virtual void wrap(ConstVecRef /*z*/, MatRef W) const { W.setIdentity(); }
  virtual void wrap_derivative(ConstVecRef /*z*/, ConstVecRef /*y0*/, MatRef dWy0) const {
    dWy0.setZero();
  }
};

// A discrete solution on a mesh; also used for tangents and increments.
struct Discrete {
  Vec tau;  // N + 1 mesh points, tau[0] = 0, tau[N] = 1
  Mat x;    // d x N mesh values
  Mat K;    // d x (N s) stage derivatives, column j s + k
  Vec z;    // globals

  int intervals() const { return static_cast<int>(x.cols()); }
  int dim() const { return static_cast<int>(x.rows()); }
  double h(int j) const { return tau[j + 1] - tau[j]; }
  // Stage value X_jk.
  Vec stage(const GaussTableau& g, int j, int k) const;
  // y(τ) and y'(τ) of the piecewise polynomial (τ in [0, 1]).
  void eval(const GaussTableau& g, double t, VecRef y, VecRef dy) const;

  Discrete& axpy(double a, const Discrete& other);  // this += a * other (same mesh)
  Discrete zero_like() const;
  double max_abs() const;  // max-norm of every unknown
};

// A scalar side condition, linearised: value + Σ_jk coeff_jk · dX_jk + glob · dz.
struct SideRow {
  double value = 0;
  Mat stage;  // d x (N s): coefficient of each stage value (empty: none)
  Vec glob;   // nz
};

// ∫_0^1 <y, v'> dτ-type rows: the Gauss quadrature weight of each stage
// times `dir` (d x N s), as the stage coefficients of a SideRow.
Mat quadrature_weights(const GaussTableau& g, const Discrete& mesh, const Mat& dir);

// Residuals of the collocation equations at U.
struct Residual {
  Mat stage;   // d x N s
  Mat step;    // d x N
  double max_abs() const;
};

// The cyclic chain left after condensation,
//   P_j x_j - x_{j+1} + U_j z = w_j  (j = 0 .. N-1),  x_N = W x_0,
// with side rows Σ_j C_j x_j + D z = e: x_1 .. x_{N-1} are eliminated in
// turn by Householder QR of the two-block column they appear in (the running
// relation E x_0 + F x_k + G z stacked on interval k's equation), so the
// products of the P_j are never formed.
class CyclicChain {
 public:
  bool factor(const std::vector<Mat>& P, const std::vector<Mat>& U, const Mat& W);
  // x (d x N), z (nz). C: N matrices nb x d. With near_singular the final
  // dense block may be singular to working precision (inverse iteration).
  bool solve(const Mat& w, std::vector<Mat> C, Mat D, Vec e, Mat& x, Vec& z,
             bool near_singular = false) const;
  double rcond() const { return rcond_; }

 private:
  int N_ = 0, d_ = 0, nz_ = 0;
  Mat W_;
  std::vector<Eigen::HouseholderQR<Mat>> qr_;
  std::vector<Mat> S0_, S1_, Sz_;  // R^{-1} times the top rows after Q^T
  Mat Ef_, Ff_, Gf_;               // final relation E x_0 + F x_N + G z
  mutable double rcond_ = 0;
};

// Newton's matrix at one point, condensed and factored; solves for any
// residual and side rows (which may change from solve to solve).
class CollocationJacobian {
 public:
  // False when z is invalid or a value is not finite.
  bool factor(BvpField& f, const GaussTableau& g, const Discrete& U);
  // The increment dU with J_colloc dU = -r and rows[i].value + lin_i(dU) = 0.
  // rows.size() must equal the number of globals. False if singular.
  // near_singular: for inverse iteration at a singular point.
  bool solve(const Residual& r, const std::vector<SideRow>& rows, Discrete& dU,
             bool near_singular = false) const;
  // Derivatives of the Gauss steps (their product is the discrete monodromy).
  const std::vector<Mat>& steps() const { return P_; }
  // Stage derivatives of a solution of the homogeneous linearised problem
  // with mesh values v_j and no change of the globals: K_j = Kx_j v_j.
  Mat stage_map(int j) const { return KK_[static_cast<std::size_t>(j)].leftCols(d_); }
  // Reciprocal condition estimate of the last solve's final dense block.
  double rcond() const { return chain_.rcond(); }

 private:
  int N_ = 0, s_ = 0, d_ = 0, nz_ = 0;
  const GaussTableau* g_ = nullptr;
  Vec tau_;
  std::vector<Eigen::PartialPivLU<Mat>> lu_;  // stage blocks M_j
  std::vector<Mat> KK_;                       // dK_j = κ_j + KK_j [dx_j; dz]
  std::vector<Mat> SS_;                       // dX_j likewise (stage values)
  std::vector<Mat> P_, U_;                    // condensed chain
  Mat M_, rhs_;                               // work space
  CyclicChain chain_;
};

// Residuals of the collocation equations at U; false when z is invalid or
// a value is not finite.
bool collocation_residual(BvpField& f, const GaussTableau& g, const Discrete& U, Residual& r);

// Mesh adaptation: the mesh that equidistributes |y^(s+1)|^(1/(s+1)),
// estimated from the jumps of the constant y^(s) between intervals. `floor`
// (relative to the mean density) bounds the ratio of interval lengths.
// Only the first `dims` components count (the orbit, not e.g. an
// eigenfunction); W is the wrap (the neighbour of the last interval is W
// times the first).
// `intervals` > 0 changes their number.
Vec adapted_mesh(const GaussTableau& g, const Discrete& U, int dims, const Mat& W,
                 int intervals = 0, double floor = 0.05);
// How unevenly the current mesh distributes that density: max over
// intervals of (density x h) / mean; 1 is perfectly equidistributed.
double mesh_imbalance(const GaussTableau& g, const Discrete& U, int dims, const Mat& W,
                      double floor = 0.05);
// U re-expressed on a new mesh (mesh values and stage derivatives of U's
// piecewise polynomial); linear in U, so it serves tangents as well.
Discrete remesh(const GaussTableau& g, const Discrete& U, const Vec& tau);

// Uniform mesh with N intervals.
Vec uniform_mesh(int N);

}  // namespace stsp::detail
