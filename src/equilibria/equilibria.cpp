#include "stsp/equilibria/equilibria.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/model/stsp_network.hpp"

namespace stsp {

void NewtonOptions::validate() const {
  if (!(ftol > 0) || !std::isfinite(ftol))
    throw InputError(fmt::format("Newton ftol = {} must be a positive number", ftol));
  if (!(xtol > 0) || !std::isfinite(xtol))
    throw InputError(fmt::format("Newton xtol = {} must be a positive number", xtol));
  if (max_iterations < 1)
    throw InputError(fmt::format("Newton max_iterations = {} must be >= 1", max_iterations));
}

void EquilibriaOptions::validate() const {
  newton.validate();
  if (!(dedup_tol > 0) || !std::isfinite(dedup_tol))
    throw InputError(fmt::format("dedup tolerance = {} must be a positive number", dedup_tol));
}

NewtonResult newton_equilibrium(const Model& m, ConstVecRef x0, const NewtonOptions& o) {
  const int n = m.dim();
  NewtonResult r;
  r.x = x0;
  Vec f(n), ftrial(n), xtrial(n), dx(n);
  Mat J(n, n);
  m.rhs(0.0, r.x, f);
  if (!f.allFinite()) {
    r.reason = "f is not finite at the start";
    r.residual = INFINITY;
    return r;
  }
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    r.residual = f.lpNorm<Eigen::Infinity>();
    m.jacobian(0.0, r.x, J);
    Eigen::FullPivLU<Mat> lu(J);
    if (lu.rank() < n) {
      r.reason = fmt::format("singular Jacobian (rank {} of {})", lu.rank(), n);
      return r;
    }
    dx = lu.solve(-f);
    // Backtracking keeps far seeds from being thrown out of the region where
    // the sigmoid is informative; the full step is always tried first so the
    // final iterations are pure Newton (quadratic).
    const double f0 = f.norm();
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      xtrial = r.x + alpha * dx;
      m.rhs(0.0, xtrial, ftrial);
      if (ftrial.allFinite() && ftrial.norm() <= (1.0 - 1e-4 * alpha) * f0) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Already at the accuracy floor: the step is below rounding.
      if (r.residual <= o.ftol) {
        r.converged = true;
        return r;
      }
      r.reason = fmt::format("line search failed at |f| = {:.3g}", r.residual);
      return r;
    }
    r.x = xtrial;
    f = ftrial;
    const double step = alpha * dx.lpNorm<Eigen::Infinity>();
    if (alpha == 1.0 && step <= o.xtol * (1.0 + r.x.lpNorm<Eigen::Infinity>()) &&
        f.lpNorm<Eigen::Infinity>() <= o.ftol) {
      r.residual = f.lpNorm<Eigen::Infinity>();
      r.converged = true;
      ++r.iterations;
      return r;
    }
  }
  r.residual = f.lpNorm<Eigen::Infinity>();
  if (r.residual <= o.ftol) {
    r.converged = true;
    return r;
  }
  r.reason = fmt::format("no convergence in {} iterations (|f| = {:.3g})", o.max_iterations,
                         r.residual);
  return r;
}

Spectrum analyse_spectrum(const Mat& J, double rel_tol) {
  Spectrum s;
  Eigen::EigenSolver<Mat> es(J, false);
  if (es.info() != Eigen::Success) throw NumericalError("eigenvalue iteration did not converge");
  s.eigenvalues = es.eigenvalues();
  std::vector<std::complex<double>> v(s.eigenvalues.data(),
                                      s.eigenvalues.data() + s.eigenvalues.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  for (std::size_t i = 0; i < v.size(); ++i) s.eigenvalues[static_cast<Eigen::Index>(i)] = v[i];
  double radius = 0;
  for (auto z : v) radius = std::max(radius, std::abs(z));
  const double tol = rel_tol * std::max(1.0, radius);
  bool marginal = false;
  for (auto z : v) {
    if (z.real() > tol) {
      ++s.unstable;
      if (std::abs(z.imag()) > tol) ++s.unstable_complex;
    } else if (z.real() >= -tol) {
      marginal = true;
    }
  }
  s.stability = s.unstable > 0 ? "unstable" : marginal ? "marginal" : "stable";
  return s;
}

bool same_state(ConstVecRef a, ConstVecRef b, double tol) {
  return (a - b).lpNorm<Eigen::Infinity>() <= tol * (1.0 + a.lpNorm<Eigen::Infinity>());
}

namespace {

// Variables of unit i, in the model's layout.
Vec unit_vars(ConstVecRef x, int units, int i) {
  const int per = static_cast<int>(x.size()) / units;
  Vec v(per);
  for (int k = 0; k < per; ++k) v[k] = x[k * units + i];
  return v;
}

std::int64_t factorial(int k) {
  std::int64_t f = 1;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

}  // namespace

Vec canonical_permutation(const Model& m, ConstVecRef x) {
  const int units = m.units();
  if (units <= 0) return x;
  std::vector<int> order(static_cast<std::size_t>(units));
  std::iota(order.begin(), order.end(), 0);
  const int per = m.dim() / units;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (int k = 0; k < per; ++k) {
      const double va = x[k * units + a], vb = x[k * units + b];
      if (va != vb) return va < vb;
    }
    return false;
  });
  Vec y(x.size());
  for (int k = 0; k < per; ++k)
    for (int i = 0; i < units; ++i) y[k * units + i] = x[k * units + order[static_cast<std::size_t>(i)]];
  return y;
}

SymmetryInfo symmetry_of(const Model& m, ConstVecRef x, double tol) {
  SymmetryInfo s;
  const int units = m.units();
  if (units <= 0) {
    s.pattern = "";
    return s;
  }
  std::vector<int> group(static_cast<std::size_t>(units), -1);
  std::vector<int> sizes;
  const double scale = tol * (1.0 + x.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < units; ++i) {
    if (group[static_cast<std::size_t>(i)] >= 0) continue;
    group[static_cast<std::size_t>(i)] = static_cast<int>(sizes.size());
    int size = 1;
    const Vec vi = unit_vars(x, units, i);
    for (int j = i + 1; j < units; ++j)
      if (group[static_cast<std::size_t>(j)] < 0 &&
          (vi - unit_vars(x, units, j)).lpNorm<Eigen::Infinity>() <= scale) {
        group[static_cast<std::size_t>(j)] = group[static_cast<std::size_t>(i)];
        ++size;
      }
    sizes.push_back(size);
  }
  std::sort(sizes.rbegin(), sizes.rend());
  s.copies = factorial(units);
  for (int k : sizes) s.copies /= factorial(k);
  s.pattern = fmt::format("{}", fmt::join(sizes, "+"));
  return s;
}

std::vector<Vec> equilibrium_seeds(const Model& m, int count, std::uint64_t seed) {
  if (count < 1) throw InputError(fmt::format("seed count {} must be >= 1", count));
  std::vector<Vec> seeds;
  Random rng(seed);
  const auto* net = dynamic_cast<const IsolatedNetwork*>(&m);
  if (!net) {
    seeds.push_back(m.default_initial_state());
    seeds.push_back(Vec::Zero(m.dim()));
    // Without a natural scale, draws cycle through three decades around the
    // size of the default start.
    const double scale = 1.0 + m.default_initial_state().lpNorm<Eigen::Infinity>();
    for (int k = 0; static_cast<int>(seeds.size()) < count; ++k) {
      const double s = scale * std::pow(10.0, k % 3);
      Vec x(m.dim());
      for (auto& v : x) v = s * rng.normal();
      seeds.push_back(x);
    }
    seeds.resize(static_cast<std::size_t>(count));
    return seeds;
  }
  const StspParameters& p = net->params();
  const int n = p.n;
  // At an equilibrium u and φ follow from x, and |x| is bounded by the
  // largest excitation (w0 / Γ) and inhibition (z0 (N-1) U_max / Γ).
  const double hi = p.w0 / p.gamma + 1.0;
  const double lo = -p.z0 * (n - 1) * p.umax / p.gamma - 1.0;
  auto state_from_x = [&](const std::vector<double>& xs) {
    Vec s(3 * n);
    for (int i = 0; i < n; ++i) {
      const double y = firing_rate(p.a, xs[static_cast<std::size_t>(i)]);
      s[i] = xs[static_cast<std::size_t>(i)];
      s[n + i] = 1.0 + (p.umax - 1.0) * y;
      s[2 * n + i] = 1.0 - s[n + i] * y / p.umax;
    }
    return s;
  };
  // A structured part (about half the budget) guarantees the symmetric and
  // one-different patterns are tried whatever the count; random draws fill up.
  const int k = std::max(2, static_cast<int>(std::sqrt(count / 2.0)));
  auto level = [&](int i) { return lo + (hi - lo) * i / (k - 1); };
  for (int i = 0; i < k && static_cast<int>(seeds.size()) < count; ++i)
    seeds.push_back(state_from_x(std::vector<double>(static_cast<std::size_t>(n), level(i))));
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k && static_cast<int>(seeds.size()) < count; ++j) {
      if (i == j) continue;
      std::vector<double> xs(static_cast<std::size_t>(n), level(j));
      xs[0] = level(i);
      seeds.push_back(state_from_x(xs));
    }
  while (static_cast<int>(seeds.size()) < count) {
    std::vector<double> xs(static_cast<std::size_t>(n));
    for (auto& v : xs) v = rng.uniform(lo, hi);
    seeds.push_back(state_from_x(xs));
  }
  return seeds;
}

EquilibriaResult find_equilibria(const Model& m, const std::vector<Vec>& seeds,
                                 const EquilibriaOptions& o) {
  o.validate();
  EquilibriaResult res;
  res.seeds = static_cast<int>(seeds.size());
  std::map<std::string, int> failure_counts;
  Mat J(m.dim(), m.dim());
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    m.check_state(seeds[s], fmt::format("seed {}", s));
    const NewtonResult nr = newton_equilibrium(m, seeds[s], o.newton);
    if (!nr.converged) {
      // Group reasons by their leading words so the list stays short.
      const std::string key = nr.reason.substr(0, nr.reason.find(" ("));
      ++failure_counts[key.substr(0, key.find(" at |f|"))];
      continue;
    }
    ++res.converged;
    auto it = std::find_if(res.equilibria.begin(), res.equilibria.end(),
                           [&](const Equilibrium& e) { return same_state(e.x, nr.x, o.dedup_tol); });
    if (it != res.equilibria.end()) {
      ++it->hits;
      continue;
    }
    Equilibrium e;
    e.x = nr.x;
    e.residual = nr.residual;
    e.iterations = nr.iterations;
    e.seed_index = static_cast<int>(s);
    e.hits = 1;
    m.jacobian(0.0, e.x, J);
    e.spectrum = analyse_spectrum(J);
    e.symmetry = symmetry_of(m, e.x, std::sqrt(o.dedup_tol));
    res.equilibria.push_back(std::move(e));
  }
  for (const auto& [reason, c] : failure_counts)
    res.failures.push_back(fmt::format("{} seeds: {}", c, reason));

  // Classes: equal canonical forms. Ordered by the canonical state so the
  // output does not depend on which seed happened to find a class first.
  std::vector<Vec> canon;
  for (const auto& e : res.equilibria) canon.push_back(canonical_permutation(m, e.x));
  std::vector<std::size_t> order(res.equilibria.size());
  std::iota(order.begin(), order.end(), 0);
  auto lex_less = [&](std::size_t a, std::size_t b) {
    const Vec& ca = canon[a];
    const Vec& cb = canon[b];
    for (Eigen::Index k = 0; k < ca.size(); ++k)
      if (std::abs(ca[k] - cb[k]) > o.dedup_tol * (1.0 + std::abs(ca[k])))
        return ca[k] < cb[k];
    // Same class: order the copies by their own states.
    const Vec& xa = res.equilibria[a].x;
    const Vec& xb = res.equilibria[b].x;
    for (Eigen::Index k = 0; k < xa.size(); ++k)
      if (xa[k] != xb[k]) return xa[k] < xb[k];
    return false;
  };
  std::sort(order.begin(), order.end(), lex_less);
  std::vector<Equilibrium> sorted;
  std::vector<Vec> sorted_canon;
  for (std::size_t i : order) {
    sorted.push_back(std::move(res.equilibria[i]));
    sorted_canon.push_back(canon[i]);
  }
  int cls = -1;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i == 0 || !same_state(sorted_canon[i - 1], sorted_canon[i], o.dedup_tol)) ++cls;
    sorted[i].symmetry_class = cls;
  }
  res.classes = cls + 1;
  res.equilibria = std::move(sorted);
  return res;
}

}  // namespace stsp
