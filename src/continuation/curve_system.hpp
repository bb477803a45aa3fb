#pragma once
// The extended systems of the equilibrium curves (curve.cpp), on a private
// copy of the model:
//   LP: f(x; p) = 0, J v = 0, c·v = 1                      (2n + 1 equations)
//   H:  f(x; p) = 0, (J^2 + κ I) v = 0, c·v = 1, d·v = 0   (2n + 2)
// in the unknowns (x, v, q1, q2) or (x, v, κ̂, q1, q2), q = p / scale and
// κ = κ̂ σ_κ. For κ = ω^2 > 0 the kernel of J^2 + κ I is the real invariant
// plane of the pair ±iω; for κ = -μ^2 < 0 that of two real eigenvalues ±μ,
// a neutral saddle; at κ = 0 the generalised kernel of a double zero
// eigenvalue, a Bogdanov-Takens point. The system stays regular through all
// three, so the curve runs through the Bogdanov-Takens point, where the
// form with ω as the unknown (J a = -ω b, J b = ω a) becomes singular.
// c and d pick one vector of the two-dimensional kernel: c = v / |v|^2 and
// d ⟂ v along the part of J v orthogonal to v at the last accepted point.
#include <memory>
#include <string>

#include "curve_derivatives.hpp"
#include "stsp/model/model.hpp"

namespace stsp::detail {

class CurveSystem {
 public:
  // kappa_scale σ_κ: the unknown is κ / σ_κ (of the order of ω at the start
  // for σ_κ = ω there), and the kernel rows are divided by σ_κ.
  CurveSystem(const Model& m, std::string p1, std::string p2, bool hopf, double scale,
              double kappa_scale = 1.0);
  int n() const { return n_; }
  bool hopf() const { return hopf_; }
  int size() const { return hopf_ ? 2 * n_ + 3 : 2 * n_ + 2; }
  int i1() const { return size() - 2; }
  int i2() const { return size() - 1; }
  int ikappa() const { return 2 * n_; }  // H only
  double scale() const { return scale_; }
  double kappa_scale() const { return kappa_scale_; }
  double p1(const Vec& y) const { return y[i1()] * scale_; }
  double p2(const Vec& y) const { return y[i2()] * scale_; }
  double kappa(const Vec& y) const { return y[ikappa()] * kappa_scale_; }
  const Model& model() const { return *m_; }
  const Vec& c() const { return c_; }
  const Vec& d() const { return d_; }
  // The normalisation vectors (d: H only).
  void set_normalisation(Vec c, Vec d = Vec()) {
    c_ = std::move(c);
    d_ = std::move(d);
  }

  bool set(double a, double b);
  bool set(const Vec& y) { return set(p1(y), p2(y)); }
  // F(y) (size() - 1 equations) and, when A is non-null, its analytic
  // Jacobian, the second derivatives of f from Multilinear.
  bool eval(const Vec& y, Vec& F, Mat* A);
  // New normalisation vectors at the accepted point y, whose v is scaled to
  // unit length (and the tangent t with it), so that the conditions stay
  // well away from degenerate however far the kernel turns.
  void renormalise(Vec& y, Vec& t);

 private:
  Mat jacobian_p(const std::string& name, ConstVecRef x, double a, double b);
  std::unique_ptr<Model> m_;
  std::string p1_, p2_;
  int n_;
  bool hopf_;
  double scale_, kappa_scale_;
  Vec c_, d_;
};

}  // namespace stsp::detail
