#include "curve_system.hpp"

#include <cmath>

#include "stsp/core/error.hpp"

namespace stsp::detail {

CurveSystem::CurveSystem(const Model& m, std::string p1, std::string p2, bool hopf, double scale,
                         double kappa_scale)
    : m_(m.clone()), p1_(std::move(p1)), p2_(std::move(p2)), n_(m.dim()), hopf_(hopf),
      scale_(scale), kappa_scale_(kappa_scale) {}

bool CurveSystem::set(double a, double b) {
  try {
    m_->set_parameter(p1_, a);
    m_->set_parameter(p2_, b);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

// dJ/dp for one parameter, by central differences (one-sided at the edge of
// the valid range); the model is left at (a, b).
Mat CurveSystem::jacobian_p(const std::string& name, ConstVecRef x, double a, double b) {
  const double p0 = name == p1_ ? a : b;
  const double h = 1e-6 * std::max(1.0, std::abs(p0));
  Mat Jp(n_, n_), Jm(n_, n_);
  auto at = [&](double p, Mat& J) {
    try {
      m_->set_parameter(name, p);
    } catch (const InputError&) {
      return false;
    }
    m_->jacobian(0.0, x, J);
    return true;
  };
  const bool up = at(p0 + h, Jp);
  const bool down = at(p0 - h, Jm);
  if (!up) at(p0, Jp);
  if (!down) at(p0, Jm);
  const double width = (up ? h : 0) + (down ? h : 0);
  m_->set_parameter(name, p0);
  if (width == 0) return Mat::Zero(n_, n_);
  return (Jp - Jm) / width;
}

bool CurveSystem::eval(const Vec& y, Vec& F, Mat* A) {
  if (!set(y)) return false;
  const int n = n_;
  const double a1 = p1(y), a2 = p2(y);
  const Vec x = y.head(n);
  const Vec v = y.segment(n, n);
  Vec f(n);
  m_->rhs(0.0, x, f);
  const Multilinear ml(*m_, x);
  const Mat& J = ml.jacobian();
  F.resize(size() - 1);
  F.head(n) = f;
  const Vec Jv = J * v;
  if (!hopf_) {
    F.segment(n, n) = Jv;
    F[2 * n] = c_.dot(v) - 1.0;
  } else {
    const double kappa = this->kappa(y);
    F.segment(n, n) = (J * Jv + kappa * v) / kappa_scale_;
    F[2 * n] = c_.dot(v) - 1.0;
    F[2 * n + 1] = d_.dot(v);
  }
  if (A) {
    A->setZero(size() - 1, size());
    Vec fp1(n), fp2(n);
    m_->parameter_derivative(p1_, 0.0, x, fp1);
    m_->parameter_derivative(p2_, 0.0, x, fp2);
    const Mat J1 = jacobian_p(p1_, x, a1, a2), J2 = jacobian_p(p2_, x, a1, a2);
    A->block(0, 0, n, n) = J;
    A->block(0, i1(), n, 1) = scale_ * fp1;
    A->block(0, i2(), n, 1) = scale_ * fp2;
    A->block(2 * n, n, 1, n) = c_.transpose();
    if (!hopf_) {
      A->block(n, 0, n, n) = ml.dJ(v);
      A->block(n, n, n, n) = J;
      A->block(n, i1(), n, 1) = scale_ * J1 * v;
      A->block(n, i2(), n, 1) = scale_ * J2 * v;
    } else {
      // d/dx J(x)^2 v = B(·, J v) + J B(·, v).
      const double s = 1.0 / kappa_scale_;
      A->block(n, 0, n, n) = s * (ml.dJ(Jv) + J * ml.dJ(v));
      A->block(n, n, n, n) = s * (J * J + kappa(y) * Mat::Identity(n, n));
      A->block(n, ikappa(), n, 1) = v;
      A->block(n, i1(), n, 1) = s * scale_ * (J1 * Jv + J * (J1 * v));
      A->block(n, i2(), n, 1) = s * scale_ * (J2 * Jv + J * (J2 * v));
      A->block(2 * n + 1, n, 1, n) = d_.transpose();
    }
  }
  return F.allFinite() && (!A || A->allFinite());
}

void CurveSystem::renormalise(Vec& y, Vec& t) {
  const int n = n_;
  if (!hopf_) {
    const Vec v = y.segment(n, n);
    c_ = v / v.squaredNorm();
    return;
  }
  const double s = 1.0 / y.segment(n, n).norm();
  // Unit |v| keeps the kernel vector's part of the arclength of order one.
  y.segment(n, n) *= s;
  t.segment(n, n) *= s;
  t.normalize();
  const Vec v = y.segment(n, n);
  c_ = v;
  if (!set(y)) return;
  Mat J(n, n);
  m_->jacobian(0.0, y.head(n), J);
  Vec w = J * v;
  w -= w.dot(v) * v;
  // |w| = 0 only where v is a real eigenvector, which a vector of the
  // kernel of a Hopf point, a neutral saddle or a Bogdanov-Takens point
  // (J v != 0 there) that tracks a balanced mix never is.
  const double wn = w.norm();
  if (wn > 0) d_ = w / wn;
}

}  // namespace stsp::detail
