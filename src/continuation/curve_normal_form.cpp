#include <cmath>
#include <complex>

#include "curve_derivatives.hpp"
#include "stsp/continuation/curve.hpp"

namespace stsp::detail {

Multilinear::Multilinear(const Model& m, ConstVecRef x)
    : m_(m), x_(x), J_(m.dim(), m.dim()), scale_(std::max(1.0, x.lpNorm<Eigen::Infinity>())) {
  m_.jacobian(0.0, x_, J_);
}

Mat Multilinear::jac_at(const Vec& x) const {
  Mat J(m_.dim(), m_.dim());
  m_.jacobian(0.0, x, J);
  return J;
}

Mat Multilinear::dJ(ConstVecRef a) const {
  const double na = a.lpNorm<Eigen::Infinity>();
  if (na == 0) return Mat::Zero(J_.rows(), J_.cols());
  const double h = 6e-6 * scale_;
  const Vec d = (h / na) * a;
  return (jac_at(x_ + d) - jac_at(x_ - d)) * (na / (2 * h));
}

Vec Multilinear::C(ConstVecRef a, ConstVecRef b, ConstVecRef c) const {
  const double na = a.lpNorm<Eigen::Infinity>(), nb = b.lpNorm<Eigen::Infinity>();
  if (na == 0 || nb == 0) return Vec::Zero(J_.rows());
  const double h = 1e-4 * scale_;
  const Vec da = (h / na) * a, db = (h / nb) * b;
  const Mat D = jac_at(x_ + da + db) - jac_at(x_ + da - db) - jac_at(x_ - da + db) +
                jac_at(x_ - da - db);
  return D * c * (na * nb / (4 * h * h));
}

CVecN Multilinear::Bc(const CVecN& a, const CVecN& b) const {
  const Vec ar = a.real(), ai = a.imag(), br = b.real(), bi = b.imag();
  const Mat Dr = dJ(ar), Di = dJ(ai);
  const Vec re = Dr * br - Di * bi, im = Dr * bi + Di * br;
  return re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
}

CVecN Multilinear::C_qqqbar(const CVecN& q) const {
  // With q = u + i w and C symmetric: C(q,q,q̄) = C(u,u,u) + C(u,w,w) + i (C(u,u,w) + C(w,w,w)).
  const Vec u = q.real(), w = q.imag();
  const Vec re = C(u, u, u) + C(u, w, w), im = C(u, u, w) + C(w, w, w);
  return re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
}

}  // namespace stsp::detail

namespace stsp {

namespace {

using CMat = Eigen::MatrixXcd;
using detail::CVecN;

// Unit null vector of M (the right singular vector of its smallest singular value).
CVecN null_vector(const CMat& M) {
  Eigen::JacobiSVD<CMat> svd(M, Eigen::ComputeFullV);
  CVecN v = svd.matrixV().col(M.cols() - 1);
  return v / v.norm();
}

}  // namespace

std::optional<double> first_lyapunov_coefficient(const Model& m, ConstVecRef x, double omega) {
  if (!(omega > 0) || !std::isfinite(omega)) return std::nullopt;
  const int n = m.dim();
  const detail::Multilinear ml(m, x);
  const Mat& A = ml.jacobian();
  const std::complex<double> iw(0, omega);
  const CMat Ac = A.cast<std::complex<double>>();
  const CMat I = CMat::Identity(n, n);
  CVecN q = null_vector(Ac - iw * I);                        // A q = iω q, <q,q> = 1
  CVecN p = null_vector(Ac.transpose() + iw * I);            // A^T p = -iω p
  const std::complex<double> pq = p.dot(q);                  // <p,q> = p̄^T q
  if (std::abs(pq) < 1e-12) return std::nullopt;
  p /= std::conj(pq);
  const CVecN qb = q.conjugate();
  const Vec Bqqb = ml.Bc(q, qb).real();                       // real for q̄ = conj(q)
  Eigen::FullPivLU<Mat> lu(A);
  if (lu.rank() < n) return std::nullopt;                    // a zero eigenvalue besides the pair
  const Vec h11 = lu.solve(Bqqb);
  const CVecN Bqq = ml.Bc(q, q);
  Eigen::FullPivLU<CMat> lu2(2.0 * iw * I - Ac);
  if (lu2.rank() < n) return std::nullopt;                   // a 1:2 resonance
  const CVecN h20 = lu2.solve(Bqq);
  const CVecN term = ml.C_qqqbar(q) - 2.0 * ml.Bc(q, h11.cast<std::complex<double>>()) +
                     ml.Bc(qb, h20);
  const double l1 = p.dot(term).real() / (2 * omega);
  if (!std::isfinite(l1)) return std::nullopt;
  return l1;
}

std::optional<double> fold_coefficient(const Model& m, ConstVecRef x) {
  const int n = m.dim();
  const detail::Multilinear ml(m, x);
  const Mat& A = ml.jacobian();
  Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec q = svd.matrixV().col(n - 1);
  const Vec p = svd.matrixU().col(n - 1);
  const double pq = p.dot(q);
  if (std::abs(pq) < 1e-12) return std::nullopt;  // a Jordan block: Bogdanov-Takens
  const double a = p.dot(ml.B(q, q)) / (2 * pq);
  if (!std::isfinite(a)) return std::nullopt;
  return a;
}

}  // namespace stsp
