#pragma once
// Second and third derivatives of a model's right-hand side as multilinear
// forms, by central differences of its analytic Jacobian: the Jacobian's
// directional derivative d/dε J(x + ε a) is the matrix of B(a, ·), and a
// second one gives C(a, b, ·). Steps are the rounding-optimal ones for first
// (ε^(1/3)) and second (ε^(1/4)) central differences, scaled by the state.
#include <complex>

#include "stsp/model/model.hpp"

namespace stsp::detail {

using CVecN = Eigen::VectorXcd;

class Multilinear {
 public:
  Multilinear(const Model& m, ConstVecRef x);
  const Mat& jacobian() const { return J_; }
  // d/dε J(x + ε a) at ε = 0.
  Mat dJ(ConstVecRef a) const;
  Vec B(ConstVecRef a, ConstVecRef b) const { return dJ(a) * b; }
  Vec C(ConstVecRef a, ConstVecRef b, ConstVecRef c) const;
  // The complex extensions (bilinear, not sesquilinear).
  CVecN Bc(const CVecN& a, const CVecN& b) const;
  // C(q, q, conj(q)).
  CVecN C_qqqbar(const CVecN& q) const;

 private:
  Mat jac_at(const Vec& x) const;
  const Model& m_;
  Vec x_;
  Mat J_;
  double scale_;
};

}  // namespace stsp::detail
