#include "arclength.hpp"

namespace stsp::detail {

std::optional<Vec> arclength_tangent(const ArcEval& eval, const Vec& Y, const Vec& ref) {
  Vec F;
  Mat A;
  if (!eval(Y, F, &A)) return std::nullopt;
  const auto n = A.rows();
  Mat B(n + 1, n + 1);
  B.topRows(n) = A;
  B.row(n) = ref.transpose();
  Vec rhs = Vec::Zero(n + 1);
  rhs[n] = 1.0;
  Eigen::FullPivLU<Mat> lu(B);
  if (lu.rank() < n + 1) return std::nullopt;
  Vec t = lu.solve(rhs);
  if (!t.allFinite() || t.norm() == 0) return std::nullopt;
  t.normalize();
  if (t.dot(ref) < 0) t = -t;
  return t;
}

std::optional<Corrected> arclength_correct(const ArcEval& eval, const Vec& base, const Vec& t,
                                           double s, double tol, int max_it) {
  Corrected c;
  c.y = base + s * t;
  Vec F;
  Mat A;
  for (c.iterations = 1; c.iterations <= max_it + 1; ++c.iterations) {
    if (!eval(c.y, F, &A)) return std::nullopt;
    c.residual = F.lpNorm<Eigen::Infinity>();
    if (c.iterations > 1 && c.residual <= tol) return c;
    if (c.iterations > max_it) break;
    const auto n = A.rows();
    Mat B(n + 1, n + 1);
    B.topRows(n) = A;
    B.row(n) = t.transpose();
    Vec r(n + 1);
    r.head(n) = -F;
    r[n] = s - t.dot(c.y - base);
    const Vec dy = Eigen::PartialPivLU<Mat>(B).solve(r);
    if (!dy.allFinite()) return std::nullopt;
    c.y += dy;
  }
  return std::nullopt;
}

}  // namespace stsp::detail
