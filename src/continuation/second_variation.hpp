#pragma once
// The flow of a model with its first and second variations in one direction,
// for the Jacobian of the cycle curves: the derivative of the bordered test
// function needs w·∂(M v)/∂z for z = (x0, p, q), which is the derivative of
// the tangent y = Φ v along the orbit. Integrated together by Dormand-Prince
// 5(4), the error test on the state alone (as VariationalFlow's default):
//   x' = f(x)                   x(0) = x0
//   Φ' = J Φ                    Φ(0) = I        (Φ(T) = M)
//   s' = J s + [f_p, f_q]       s(0) = 0        (s(T) = ∂φ/∂(p, q))
//   y' = J y                    y(0) = v
//   η' = J η + B(y) [Φ, s] + [0, ∂_x f_p y, ∂_x f_q y],   η(0) = 0
// with B(y) = d/dε J(x + ε y), the matrix of D²f(y, ·) (the second
// derivative is symmetric, so it is also D²f(·, y)), and ∂_x f_p y =
// d/dε f_p(x + ε y): central differences of the analytic Jacobian and of the
// analytic df/dp, as the equilibrium curves take their second derivatives.
// η(T) = ∂(M v)/∂(x0, p, q), n x (n + 2). Several directions v_1..v_k ride
// along on the same steps (y_j, η_j for each), since the NS curves need four.
#include <string>
#include <vector>

#include "stsp/integrate/integrator.hpp"
#include "stsp/model/model.hpp"

namespace stsp::detail {

struct SecondVariation {
  Vec phi;  // x(T)
  Mat M;    // Φ(T)
  Mat S;    // n x 2: ∂φ/∂p, ∂φ/∂q
  Vec y;    // M v
  Mat H;    // n x (n + 2): ∂(M v)/∂(x0, p, q)
};

struct SecondVariations {
  Vec phi;
  Mat M, S;
  Mat Y;               // n x k: M v_j
  std::vector<Mat> H;  // k of n x (n + 2): ∂(M v_j)/∂(x0, p, q)
};

// m carries the parameter values; p and q are the names of the two columns.
// Only io.rtol, io.atol, io.max_step and io.max_steps are used (the method is
// always Dormand-Prince). Throws NumericalError on a step-size collapse, too
// many steps or a non-finite derivative.
SecondVariation second_variation(const Model& m, const std::string& p, const std::string& q,
                                 ConstVecRef x0, double T, ConstVecRef v,
                                 const IntegratorOptions& io);

// The same for the columns of V (n x k), on one integration; for k = 1 it
// is second_variation's arithmetic exactly.
SecondVariations second_variations(const Model& m, const std::string& p, const std::string& q,
                                   ConstVecRef x0, double T, const Mat& V,
                                   const IntegratorOptions& io);

}  // namespace stsp::detail
