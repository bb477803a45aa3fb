#include "arclength.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp::detail {

void check_arclength_steps(const char* what, const ArclengthSteps& s) {
  auto bad = [what](const char* name, double v) {
    throw InputError(fmt::format("{} {} = {} is invalid", what, name, v));
  };
  if (!(s.ds >= 0) || !std::isfinite(s.ds)) bad("ds", s.ds);
  if (!(s.ds_min >= 0) || !std::isfinite(s.ds_min)) bad("ds_min", s.ds_min);
  if (!(s.ds_max >= 0) || !std::isfinite(s.ds_max)) bad("ds_max", s.ds_max);
  if (s.max_points < 2) bad("max_points", s.max_points);
  if (!(s.newton_tol > 0)) bad("newton_tol", s.newton_tol);
  if (s.newton_max_iterations < 1) bad("newton_max_iterations", s.newton_max_iterations);
  if (!(s.max_turn > 0 && s.max_turn < 3.2)) bad("max_turn", s.max_turn);
  if (!(s.locate_tol > 0 && s.locate_tol < 1)) bad("locate_tol", s.locate_tol);
}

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
