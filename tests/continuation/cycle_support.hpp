#pragma once
// Shared by the cycle and curve tests: the C1 rotating wave and second
// methods (shooting with periodic-QR multipliers) for its special points.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/stsp_network.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/orbit/floquet.hpp"
#include "stsp/orbit/shooting.hpp"

namespace stsp::test {

inline std::vector<const CycleSpecialPoint*> of_type(const CycleBranch& b, const std::string& type) {
  std::vector<const CycleSpecialPoint*> out;
  for (const auto& s : b.special)
    if (s.type == type) out.push_back(&s);
  return out;
}

inline std::vector<const SpecialPoint*> of_type(const EquilibriumBranch& b, const std::string& type) {
  std::vector<const SpecialPoint*> out;
  for (const auto& s : b.special)
    if (s.type == type) out.push_back(&s);
  return out;
}

inline const CycleSpecialPoint* first_lpc(const CycleBranch& br) {
  const auto lpc = of_type(br, "LPC");
  return lpc.empty() ? nullptr : lpc[0];
}

// An LPC curve from the z0 branch's fold, in w0 up to `target`.
inline CurveOptions lpc_options(double target) {
  CurveOptions o;
  o.type = "LPC";
  o.parameter = "z0";
  o.vary = "w0";
  o.target = target;
  return o;
}

inline ContinuationOptions towards(const std::string& p, double target) {
  ContinuationOptions o;
  o.parameter = p;
  o.target = target;
  return o;
}

inline StspParameters preset(const std::string& name) {
  for (const auto& pr : load_presets())
    if (pr.name == name) return pr.apply();
  ADD_FAILURE() << "no preset " << name;
  return {};
}

inline AttractorResult c1_attractor(const Model& m) {
  AttractorResult a = find_attractor(m, m.default_initial_state(), OrbitOptions{});
  EXPECT_EQ(a.kind, AttractorKind::Cycle) << a.message;
  return a;
}

inline CycleContinuationOptions c1_options(const std::string& param, double target) {
  CycleContinuationOptions o;
  o.base.parameter = param;
  o.base.target = target;
  return o;
}

inline CycleBranch c1_branch(const Model& m, const std::string& param, double target,
                             double max_period = INFINITY) {
  const AttractorResult a = c1_attractor(m);
  CycleContinuationOptions o = c1_options(param, target);
  o.max_period = max_period;
  return continue_cycle(m, a.orbit.x0(), a.orbit.period, o);
}

inline IntegratorOptions accurate() {
  IntegratorOptions o;
  o.method = Method::Dopri5;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

struct ShotCycle {
  bool converged = false;
  Vec x0;
  double period = 0;
  FloquetResult floquet;
};

// The cycle at p by single shooting from (x0, T), multipliers by periodic QR.
inline ShotCycle shoot_at(const Model& m, const std::string& param, double p, const Vec& x0,
                          double T) {
  auto mm = m.clone();
  mm->set_parameter(param, p);
  ShootingOptions so;
  so.integrator = accurate();
  so.tolerance = 1e-11;
  const ShootingResult r = shoot(*mm, x0, T, so);
  ShotCycle c;
  c.converged = r.converged;
  if (!r.converged) return c;
  c.x0 = r.x0();
  c.period = r.period;
  c.floquet = floquet_analysis(*mm, c.x0, c.period, r.monodromy_factors);
  return c;
}

inline Vec integrate_to(const Model& m, const std::string& param, double p, const Vec& x0, double t) {
  auto mm = m.clone();
  mm->set_parameter(param, p);
  auto integ = make_integrator(*mm, accurate());
  integ->reset(0.0, x0);
  integ->advance(t);
  return integ->state();
}

// The parameter of the cycle with period T by shooting: Newton on (x0, p)
// at the fixed period, phase anchored at the guess.
inline double p_at_period(const Model& m, const std::string& param, double T, Vec& x0, double p) {
  auto mm = m.clone();
  mm->set_parameter(param, p);
  ShootingProblem prob(*mm, 1, accurate(), param);
  Vec f(m.dim());
  mm->rhs(0.0, x0, f);
  prob.set_phase_anchor(x0, f);
  const int n = m.dim();
  Vec z(n + 1), r(n + 1), dp;
  Mat J;
  for (int it = 0; it < 30; ++it) {
    z.head(n) = x0;
    z[n] = T;
    prob.evaluate(z, r, &J, &dp);
    J.col(n) = dp;
    const Vec d = -J.fullPivLu().solve(r);
    x0 += d.head(n);
    p += d[n];
    mm->set_parameter(param, p);
    if (d.lpNorm<Eigen::Infinity>() < 1e-13 * (1 + std::abs(p))) break;
  }
  return p;
}

// A fold of cycles by shooting: along the branch parametrised by its period
// (regular through the fold) the parameter is extremal there; the vertex of
// the parabola through three periods around the fold's (its error falls as
// dT^2: 1e-4 T leaves ~1e-11 on the STSP folds).
inline double fold_by_shooting(const Model& m, const std::string& param, const CycleSpecialPoint& sp) {
  const double T = sp.point.period, dT = 1e-4 * T;
  double ps[3];
  for (int k = -1; k <= 1; ++k) {
    Vec x = sp.point.x0;
    ps[k + 1] = p_at_period(m, param, T + k * dT, x, sp.point.p);
  }
  // Vertex of the parabola through (-dT, p0), (0, p1), (dT, p2).
  const double a = 0.5 * (ps[0] - 2 * ps[1] + ps[2]) / (dT * dT);
  const double b = 0.5 * (ps[2] - ps[0]) / dT;
  return ps[1] - b * b / (4 * a);
}

// Multiple shooting over `segments` pieces of the orbit, started from a
// collocation profile (single shooting cannot hold an orbit whose
// multipliers exceed ~1e8): the cycle at p with its periodic-QR multipliers.
inline ShotCycle shoot_profile(const Model& m, const std::string& param, double p,
                               const CollocationProfile& prof, int segments) {
  auto mm = m.clone();
  mm->set_parameter(param, p);
  ShootingProblem prob(*mm, segments, accurate());
  Mat states(m.dim(), segments);
  for (int k = 0; k < segments; ++k) states.col(k) = prof.state(k * prof.period / segments);
  Vec f(m.dim());
  mm->rhs(0.0, states.col(0), f);
  prob.set_phase_anchor(states.col(0), f);
  Vec z = prob.pack(states, prof.period), r(prob.size());
  Mat J;
  ShotCycle c;
  // Newton on the multiple-shooting residual (dense: a few hundred
  // unknowns); the increments bottom out at the integration's noise times
  // the problem's condition, so convergence is judged on the residual.
  for (int it = 0; it < 30 && !c.converged; ++it) {
    prob.evaluate(z, r, &J);
    const Vec d = -J.partialPivLu().solve(r);
    z += d;
    c.converged = r.lpNorm<Eigen::Infinity>() < 1e-11 * (1 + z.lpNorm<Eigen::Infinity>()) &&
                  d.lpNorm<Eigen::Infinity>() < 1e-8;
  }
  if (!c.converged) return c;
  std::vector<Mat> segs, factors;
  prob.evaluate(z, r, nullptr, nullptr, &segs, &factors);
  c.x0 = prob.states(z).col(0);
  c.period = prob.period(z);
  c.floquet = floquet_analysis(*mm, c.x0, c.period, factors);
  return c;
}

// A period doubling by multiple shooting from the special point's orbit.
inline double pd_by_multiple_shooting(const Model& m, const std::string& param,
                                      const CycleSpecialPoint& sp, int segments) {
  auto g = [&](double p) {
    const ShotCycle c = shoot_profile(m, param, p, sp.orbit, segments);
    EXPECT_TRUE(c.converged) << "multiple shooting at " << param << " = " << p;
    if (!c.converged) return double(NAN);
    double best = INFINITY, lm = NAN;
    for (Eigen::Index k = 0; k < c.floquet.multipliers.size(); ++k) {
      const double d = std::abs(c.floquet.multipliers[k] + 1.0);
      if (d < best) {
        best = d;
        lm = std::log(c.floquet.modulus[k]);
      }
    }
    return lm;
  };
  double p0 = sp.point.p, p1 = p0 + 1e-6 * (1 + std::abs(p0));
  double g0 = g(p0), g1 = g(p1);
  for (int it = 0; it < 30 && std::abs(p1 - p0) > 1e-13 * (1 + std::abs(p1)); ++it) {
    const double p2 = p1 - g1 * (p1 - p0) / (g1 - g0);
    p0 = p1;
    g0 = g1;
    p1 = p2;
    g1 = g(p1);
  }
  return p1;
}

// The parameter at which the cycle has period T, by multiple shooting from
// a profile: Newton on (segment starts, p) at the fixed period.
inline double p_at_period_multi(const Model& m, const std::string& param, double T,
                                const CollocationProfile& prof, double p, int segments) {
  auto mm = m.clone();
  mm->set_parameter(param, p);
  ShootingProblem prob(*mm, segments, accurate(), param);
  Mat states(m.dim(), segments);
  for (int k = 0; k < segments; ++k) states.col(k) = prof.state(k * prof.period / segments);
  Vec f(m.dim());
  mm->rhs(0.0, states.col(0), f);
  prob.set_phase_anchor(states.col(0), f);
  Vec z = prob.pack(states, T), r(prob.size()), dp;
  Mat J;
  const int N = prob.size();
  for (int it = 0; it < 30; ++it) {
    z[N - 1] = T;
    prob.evaluate(z, r, &J, &dp);
    J.col(N - 1) = dp;
    const Vec d = -J.partialPivLu().solve(r);
    z.head(N - 1) += d.head(N - 1);
    p += d[N - 1];
    mm->set_parameter(param, p);
    if (d.lpNorm<Eigen::Infinity>() < 1e-12 * (1 + std::abs(p))) break;
  }
  return p;
}

inline Vec symmetric_equilibrium(const Model& m) {
  const auto res = find_equilibria(m, equilibrium_seeds(m, 100, 2));
  for (const auto& e : res.equilibria)
    if (e.symmetry.pattern == "3") return e.x;
  ADD_FAILURE() << "no symmetric equilibrium";
  return Vec::Zero(m.dim());
}

}  // namespace stsp::test
