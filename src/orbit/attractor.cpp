// From a start to a classified attractor, and the census of attractors over
// many starts.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/model/stsp_network.hpp"
#include "internal.hpp"

namespace stsp {

std::string attractor_kind_name(AttractorKind k) {
  switch (k) {
    case AttractorKind::Cycle: return "cycle";
    case AttractorKind::Equilibrium: return "equilibrium";
    case AttractorKind::Unresolved: return "unresolved";
    case AttractorKind::Failed: return "failed";
  }
  return "?";
}

void OrbitOptions::validate() const {
  transient.validate();
  shooting.validate();
  if (samples < 12 || samples % 12 != 0)
    throw InputError(fmt::format("orbit samples = {} must be a positive multiple of 12", samples));
  if (!(symmetry_tolerance > 0))
    throw InputError(fmt::format("symmetry tolerance = {} must be > 0", symmetry_tolerance));
  if (!(equilibrium_tolerance > 0))
    throw InputError(fmt::format("equilibrium tolerance = {} must be > 0", equilibrium_tolerance));
  if (krylov.leading < 1)
    throw InputError(fmt::format("leading multipliers = {} must be >= 1", krylov.leading));
}

AttractorResult find_attractor(const Model& m, ConstVecRef start, const OrbitOptions& o) {
  o.validate();
  AttractorResult a;
  a.path = resolve_shooting_path(o.path, m.dim());
  const bool matrix_free = a.path == ShootingPath::MatrixFree;
  if (matrix_free) {
    o.krylov.validate(m.dim());
    if (o.shooting.segments != 1)
      throw InputError(fmt::format("matrix-free shooting takes 1 segment, not {}",
                                   o.shooting.segments));
    a.leading = o.krylov.leading;
  }
  try {
    a.transient = detect_oscillation(m, start, o.transient);
  } catch (const NumericalError& e) {
    a.message = fmt::format("transient run failed: {}", e.what());
    return a;
  }
  const TransientResult& tr = a.transient;
  if (tr.kind == TransientKind::Unresolved) {
    a.kind = AttractorKind::Unresolved;
    a.message = tr.message;
    return a;
  }
  if (tr.kind == TransientKind::Equilibrium) {
    a.equilibrium = refine_equilibrium(m, tr.x, o.equilibrium_tolerance);
    if (!a.equilibrium.converged) {
      a.message = fmt::format("equilibrium refinement: {}", a.equilibrium.message);
      return a;
    }
    a.kind = AttractorKind::Equilibrium;
    a.message = "ok";
    return a;
  }
  try {
    a.orbit = matrix_free ? shoot_matrix_free(m, tr.x, tr.period, o.shooting, o.krylov)
                          : shoot(m, tr.x, tr.period, o.shooting);
    if (!a.orbit.converged) {
      a.message = a.orbit.message;
      return a;
    }
    a.floquet = matrix_free ? leading_floquet(m, a.orbit.x0(), a.orbit.period,
                                              o.shooting.integrator, o.krylov)
                            : floquet_analysis(m, a.orbit.x0(), a.orbit.period,
                                               a.orbit.monodromy_factors);
    a.character = characterise_orbit(m, a.orbit.x0(), a.orbit.period,
                                     sampling_integrator(o.shooting.integrator), o.samples,
                                     o.symmetry_tolerance);
  } catch (const NumericalError& e) {
    a.message = fmt::format("cycle analysis failed: {}", e.what());
    return a;
  }
  if (a.character.traversals > 1) {
    a.message = fmt::format("shooting converged to {} traversals of a cycle of period {:.10g}",
                            a.character.traversals, a.orbit.period / a.character.traversals);
    return a;
  }
  a.kind = AttractorKind::Cycle;
  a.message = "ok";
  return a;
}

namespace {

// Scaled distance from a point to a sampled orbit: between samples the
// orbit is the cubic Hermite interpolant through the states and their
// velocities, which is accurate to O(h^4) where a polygon is only O(h^2).
double distance_to_orbit(const Model& m, const Trajectory& tr, const Vec& p, const Vec& scale) {
  // The last sample repeats the first: the orbit is periodic in the index.
  const Eigen::Index M = tr.x.cols() - 1;
  auto d2 = [&](const Vec& x) { return ((x - p).cwiseQuotient(scale)).squaredNorm(); };
  Eigen::Index best = 0;
  double bd = INFINITY;
  for (Eigen::Index j = 0; j < M; ++j) {
    const double v = d2(tr.x.col(j));
    if (v < bd) bd = v, best = j;
  }
  const int n = m.dim();
  Vec f0(n), f1(n), x(n);
  for (Eigen::Index a : {(best + M - 1) % M, best}) {
    const double h = tr.t[a + 1] - tr.t[a];
    const Vec x0 = tr.x.col(a), x1 = tr.x.col(a + 1);
    m.rhs(0.0, x0, f0);
    m.rhs(0.0, x1, f1);
    auto at = [&](double s) {
      const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
      const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
      x = h00 * x0 + h10 * h * f0 + h01 * x1 + h11 * h * f1;
      return d2(x);
    };
    double lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) {  // golden-section search on [0, 1]
      const double g = 0.6180339887498949;
      const double s1 = hi - g * (hi - lo), s2 = lo + g * (hi - lo);
      if (at(s1) < at(s2)) hi = s2;
      else lo = s1;
    }
    bd = std::min(bd, at(0.5 * (lo + hi)));
  }
  return std::sqrt(bd);
}

}  // namespace

std::vector<Vec> random_initial_states(const Model& m, int count, std::uint64_t seed) {
  Random g(seed);
  return random_initial_states(m, count, g);
}

std::vector<Vec> random_initial_states(const Model& m, int count, Random& g) {
  if (count < 0) throw InputError(fmt::format("number of starts {} must be >= 0", count));
  std::vector<Vec> out;
  const auto* net = dynamic_cast<const IsolatedNetwork*>(&m);
  for (int k = 0; k < count; ++k) {
    Vec x(m.dim());
    if (net) {
      const StspParameters& p = net->params();
      const double xlo = -(p.n - 1) * p.z0 * p.umax / p.gamma, xhi = p.w0 / p.gamma;
      for (int i = 0; i < p.n; ++i) {
        x[i] = g.uniform(xlo, xhi);
        x[p.n + i] = p.umax > 1 ? g.uniform(1.0, p.umax) : 1.0;
        x[2 * p.n + i] = g.uniform(0.0, 1.0);
      }
    } else {
      const Vec d = m.default_initial_state();
      for (int i = 0; i < m.dim(); ++i) {
        const double w = std::max(1.0, std::abs(d[i]));
        x[i] = g.uniform(d[i] - w, d[i] + w);
      }
    }
    out.push_back(std::move(x));
  }
  return out;
}

bool same_attractor(const Model& m, const AttractorResult& a, const AttractorResult& b,
                    double tol) {
  if (a.kind != b.kind) return false;
  if (a.kind == AttractorKind::Equilibrium) {
    for (const auto& p : detail::unit_permutations(m)) {
      const Vec pa = detail::permuted(m, p, a.equilibrium.x);
      const double d = ((pa - b.equilibrium.x).array().abs() /
                        (1.0 + b.equilibrium.x.array().abs())).maxCoeff();
      if (d <= tol) return true;
    }
    return false;
  }
  if (a.kind != AttractorKind::Cycle) return false;
  if (std::abs(a.orbit.period - b.orbit.period) > tol * b.orbit.period) return false;
  const Mat& X = b.character.samples.x;
  // A variable that stays (nearly) constant on the orbit is measured on the
  // scale of the largest range: its numerical drift must not count.
  const Vec range = X.rowwise().maxCoeff() - X.rowwise().minCoeff();
  const Vec scale = range.cwiseMax(1e-3 * range.maxCoeff()).cwiseMax(1e-12);
  for (const auto& p : detail::unit_permutations(m))
    if (distance_to_orbit(m, b.character.samples, detail::permuted(m, p, a.orbit.x0()), scale) <= tol)
      return true;
  return false;
}

std::vector<AttractorClass> attractor_census(const Model& m, const std::vector<Vec>& starts,
                                             const OrbitOptions& o) {
  std::vector<AttractorClass> classes;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    AttractorResult a = find_attractor(m, starts[s], o);
    auto it = std::find_if(classes.begin(), classes.end(), [&](const AttractorClass& c) {
      const auto& r = c.representative;
      if (a.kind == AttractorKind::Unresolved || a.kind == AttractorKind::Failed)
        return r.kind == a.kind;
      return same_attractor(m, a, r);
    });
    if (it == classes.end()) classes.push_back({std::move(a), {static_cast<int>(s)}});
    else it->starts.push_back(static_cast<int>(s));
  }
  return classes;
}

}  // namespace stsp
