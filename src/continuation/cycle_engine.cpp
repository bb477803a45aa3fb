#include "cycle_engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <map>
#include <numeric>
#include <cstdint>

#include "arclength.hpp"
#include "roots.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/equilibria/search.hpp"

namespace stsp::detail {

namespace {

constexpr double kRangeArclength = 10.0;  // the start-to-target range spans this much arclength
constexpr double kMaxCorrection = 0.3;    // largest corrector displacement relative to the step
constexpr double kMeshImbalance = 1.3;    // adapt the mesh when it is this uneven
constexpr double kTargetCorrection = 0.02; // corrector displacement aimed at, relative to the step
// Beyond these the multipliers do not say whether a special point is one.
constexpr double kMaxFoldTolerance = 1e-2;
constexpr double kMaxCrossingTolerance = 1e-4;
// A trivial multiplier this far from 1 (away from a fold) means the Floquet
// analysis no longer resolves the orbit.
constexpr double kMaxTrivialError = 1e-4;
// A doubled branch has rejoined its primary when x(t + T/2) - x(t) is this
// small against the orbit's size (and shrinking): the quadratic extrapolation
// in its square is then good to about its sixth power.
constexpr double kDoublingEnd = 0.02;
// Seed of the random start vectors of the inverse iterations at a switch.
constexpr std::uint64_t kSwitchSeed = 20240611;

// The size of a Newton increment relative to the solution, per block.
double increment_size(const Discrete& U, const Discrete& dU) {
  double r = dU.x.lpNorm<Eigen::Infinity>() / (1.0 + U.x.lpNorm<Eigen::Infinity>());
  r = std::max(r, dU.K.lpNorm<Eigen::Infinity>() / (1.0 + U.K.lpNorm<Eigen::Infinity>()));
  for (Eigen::Index i = 0; i < U.z.size(); ++i)
    r = std::max(r, std::abs(dU.z[i]) / (1.0 + std::abs(U.z[i])));
  return r;
}

Discrete difference(const Discrete& a, const Discrete& b) {
  Discrete d = a;
  d.axpy(-1.0, b);
  return d;
}

// Nontrivial log-moduli ln|mu|, largest first.
std::vector<double> nontrivial_logs(const FloquetResult& fl, double period) {
  std::vector<double> v;
  for (Eigen::Index k = 0; k < fl.multipliers.size(); ++k)
    if (k != fl.trivial) v.push_back(fl.exponents[k] * period);
  std::sort(v.rbegin(), v.rend());
  return v;
}

// The nontrivial multiplier of rank r (by decreasing modulus).
std::complex<double> nontrivial_at(const FloquetResult& fl, int r) {
  int c = 0;
  for (Eigen::Index k = 0; k < fl.multipliers.size(); ++k) {
    if (k == fl.trivial) continue;
    if (c++ == r) return fl.multipliers[k];
  }
  return {NAN, NAN};
}

// The value at u = 0 of the quadratic through (u[i], y[i]), i = 0, 1, 2.
double extrapolate_to_zero(const double (&u)[3], const std::array<double, 3>& y) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    double w = 1;
    for (int j = 0; j < 3; ++j)
      if (j != i) w *= (0.0 - u[j]) / (u[i] - u[j]);
    sum += w * y[i];
  }
  return sum;
}

// The nontrivial multiplier closest to +1.
std::complex<double> nearest_one(const FloquetResult& fl) {
  std::complex<double> best(NAN, NAN);
  double dist = INFINITY;
  for (Eigen::Index k = 0; k < fl.multipliers.size(); ++k) {
    if (k == fl.trivial) continue;
    const double d = std::abs(fl.multipliers[k] - 1.0);
    if (d < dist) {
      dist = d;
      best = fl.multipliers[k];
    }
  }
  return best;
}

}  // namespace

CycleField::CycleField(const Model& m, std::string parameter)
    : m_(m.clone()), param_(std::move(parameter)), n_(m.dim()), S_(Mat::Identity(n_, n_)),
      J_(n_, n_), f_(n_), fp_(n_) {
  (void)m_->parameter(param_);  // rejects unknown names up front
}

Mat unit_permutation(const Model& m, const std::vector<int>& perm) {
  const int n = m.dim(), u = m.units();
  Mat S = Mat::Zero(n, n);
  for (int v = 0; v < n / u; ++v)
    for (int i = 0; i < u; ++i) S(v * u + perm[static_cast<std::size_t>(i)], v * u + i) = 1.0;
  return S;
}

bool CycleField::prepare(ConstVecRef z) {
  T_ = z[kT];
  if (!(T_ > 0) || !std::isfinite(T_) || !std::isfinite(z[kP])) return false;
  if (m_->parameter(param_) != z[kP]) {
    try {
      m_->set_parameter(param_, z[kP]);
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
}

void CycleField::value(ConstVecRef y, VecRef G) {
  m_->rhs(0.0, y, G);
  G *= T_ / k_;
}

void CycleField::linear(ConstVecRef y, VecRef G, MatRef Gy, MatRef Gz) {
  m_->rhs(0.0, y, f_);
  m_->jacobian(0.0, y, J_);
  m_->parameter_derivative(param_, 0.0, y, fp_);
  const double tk = T_ / k_;
  G = tk * f_;
  Gy = tk * J_;
  Gz.col(kT) = f_ / k_;
  Gz.col(kP) = tk * fp_;
}

CycleEngine::CycleEngine(const Model& m, const CycleContinuationOptions& o, double p_start)
    : o_(o), g_(GaussTableau::get(o.degree)), field_(m, o.base.parameter), n_(m.dim()),
      p0_(p_start) {
  const double span = std::abs(o.base.target - p_start);
  sigma_ = span > 0 ? span / kRangeArclength : 1.0;
  dir_ = o.base.target >= p_start ? 1.0 : -1.0;
  wp_ = 1.0 / (sigma_ * sigma_);
  wT_ = 0.0;
}

Mat CycleEngine::stages(const Discrete& U) const {
  const int N = U.intervals(), s = g_.s;
  Mat X(U.dim(), N * s);
  for (int j = 0; j < N; ++j) {
    const double h = U.h(j);
    for (int k = 0; k < s; ++k) {
      auto c = X.col(j * s + k);
      c = U.x.col(j);
      for (int l = 0; l < s; ++l) c += h * g_.A(k, l) * U.K.col(j * s + l);
    }
  }
  return X;
}

double CycleEngine::dot(const Discrete& a, const Discrete& b) const {
  const Mat Xa = stages(a), Xb = stages(b);
  const int N = a.intervals(), s = g_.s;
  double sum = 0;
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < s; ++k) sum += a.h(j) * g_.b[k] * Xa.col(j * s + k).dot(Xb.col(j * s + k));
  return sum + wT_ * a.z[kT] * b.z[kT] + wp_ * a.z[kP] * b.z[kP];
}

CycleEngine::Lin CycleEngine::phase_lin(const Discrete& mesh, const Mat& Xref,
                                        const Mat& Kref) const {
  Lin l;
  l.W = quadrature_weights(g_, mesh, Kref);
  // Scaled by the reference's L2 norm so that the row does not vanish with
  // the amplitude (next to a Hopf point).
  l.W /= std::sqrt(std::max((l.W.array() * Kref.array()).sum(), 1e-300));
  l.X0 = Xref;
  l.g = Vec::Zero(mesh.z.size());
  l.z0 = Vec::Zero(mesh.z.size());
  return l;
}

CycleEngine::Lin CycleEngine::arc_lin(const Discrete& base, const Discrete& tan, double s) const {
  Lin l;
  l.W = quadrature_weights(g_, base, stages(tan));
  l.X0 = stages(base);
  l.g = Vec::Zero(base.z.size());
  l.g[kT] = wT_ * tan.z[kT];
  l.g[kP] = wp_ * tan.z[kP];
  l.z0 = base.z;
  l.c = s;
  return l;
}

CycleEngine::Lin CycleEngine::fix_lin(int nz, int index, double value) const {
  Lin l;
  l.g = Vec::Zero(nz);
  l.g[index] = 1.0;
  l.z0 = Vec::Zero(nz);
  l.c = value;
  return l;
}

std::vector<SideRow> CycleEngine::evaluate(const Rows& rows, const Discrete& V) const {
  std::vector<SideRow> out(rows.size());
  Mat XV;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Lin& l = rows[i];
    SideRow& r = out[i];
    r.stage = l.W;
    r.glob = l.g;
    r.value = l.g.dot(V.z - l.z0) - l.c;
    if (l.W.size() > 0) {
      if (XV.size() == 0) XV = stages(V);
      r.value += (l.W.array() * (XV - l.X0).array()).sum();
    }
  }
  return out;
}

bool CycleEngine::correct(Discrete& U, const Rows& rows, const CollocationJacobian* chord,
                          CollocationJacobian& scratch, int& iterations, double& residual) {
  const CollocationJacobian* J = chord;
  auto refactor = [&]() {
    if (!scratch.factor(field_, g_, U)) return false;
    ++factorizations_;
    J = &scratch;
    return true;
  };
  if (!J && !refactor()) return false;
  bool fresh = chord == nullptr;  // J was factored at the previous iterate
  double prev = INFINITY;
  Residual r;
  Discrete dU;
  for (iterations = 1; iterations <= o_.max_iterations; ++iterations) {
    if (!collocation_residual(field_, g_, U, r)) return false;
    if (!J->solve(r, evaluate(rows, U), dU)) {
      if (J == &scratch || !refactor() || !J->solve(r, evaluate(rows, U), dU)) return false;
    }
    const double step = increment_size(U, dU);
    U.axpy(1.0, dU);
    if (!U.x.allFinite() || !U.K.allFinite() || !U.z.allFinite()) return false;
    if (step <= o_.tolerance) {
      if (!collocation_residual(field_, g_, U, r)) return false;
      residual = r.max_abs();
      return true;
    }
    // Next to a branch point (a Hopf end) rounding limits what Newton can
    // reach: a fresh Newton step that no longer contracts, within a
    // thousand times the tolerance, is as converged as the arithmetic allows.
    if (J == &scratch && fresh && iterations >= 2 && step > 0.5 * prev && step <= 1e3 * o_.tolerance) {
      if (!collocation_residual(field_, g_, U, r)) return false;
      residual = r.max_abs();
      return true;
    }
    if (step > 10.0 * prev) return false;  // diverging
    // A chord iteration that contracts slowly: Newton at the current iterate
    // when the chord would need more solves than a factorization costs
    // (about ten on the STSP network).
    fresh = false;
    const double rho = step / prev;
    if (iterations >= 2 &&
        (rho > 0.7 || std::log(o_.tolerance / step) / std::log(std::max(rho, 1e-300)) > 10.0)) {
      if (!refactor()) return false;
      fresh = true;
    }
    prev = step;
  }
  return false;
}

std::optional<Discrete> CycleEngine::tangent(const Discrete& U, const Mat& Kref,
                                             const Discrete& prev, const CollocationJacobian& J) {
  Residual r0;
  r0.stage = Mat::Zero(U.dim(), U.K.cols());
  r0.step = Mat::Zero(U.dim(), U.intervals());
  auto rows = evaluate({phase_lin(U, stages(U), Kref), arc_lin(U, prev, 0.0)}, U);
  rows[0].value = 0.0;
  rows[1].value = -1.0;
  Discrete t;
  if (!J.solve(r0, rows, t)) return std::nullopt;
  const double nt = norm(t);
  if (!(nt > 0) || !std::isfinite(nt)) return std::nullopt;
  t.axpy(1.0 / nt - 1.0, t);
  return t;
}

bool CycleEngine::floquet(const Discrete& U, const CollocationJacobian& J, CyclePoint& pt) {
  if (!field_.prepare(U.z)) return false;
  try {
    const int k = field_.fraction();
    if (k == 1) {
      pt.floquet = floquet_analysis(field_.model(), U.x.col(0), U.z[kT], J.steps());
    } else {
      // The monodromy of the whole orbit is (S^-1 Φ)^k, Φ the reduced segment's.
      std::vector<Mat> factors = J.steps();
      factors.push_back(field_.shift().transpose());
      pt.floquet = floquet_analysis(field_.model(), U.x.col(0), U.z[kT], factors, k);
    }
  } catch (const NumericalError&) {
    return false;
  }
  {
    // Local check of the discrete propagators: P_j maps the flow direction
    // at x_j to the one at x_{j+1} up to the method's local error.
    const int N = U.intervals();
    Vec G0(n_), G1(n_), Gn(n_);
    double worst = 0, scale = 0;
    field_.value(U.x.col(0), G0);
    Gn = G0;
    for (int j = 0; j < N; ++j) {
      if (j + 1 < N) field_.value(U.x.col(j + 1), G1);
      else G1 = field_.shift() * Gn;
      worst = std::max(worst, (J.steps()[static_cast<std::size_t>(j)] * G0 - G1).norm());
      scale = std::max(scale, G0.norm());
      G0 = G1;
    }
    pt.local_error = worst / scale;
  }
  const auto& fl = pt.floquet;
  const double band = std::max(o_.unit_band, 10.0 * fl.trivial_distance);
  pt.outside = 0;
  for (double l : nontrivial_logs(fl, U.z[kT]))
    if (l > band) ++pt.outside;
  return true;
}

CyclePoint CycleEngine::describe(const Discrete& U, const Discrete& t, int iterations,
                                 double residual) const {
  CyclePoint pt;
  pt.p = U.z[kP];
  pt.period = U.z[kT];
  pt.x0 = U.x.col(0);
  pt.residual = residual;
  pt.iterations = iterations;
  pt.tangent_p = t.z[kP] * std::sqrt(wp_);
  const Mat X = stages(U);
  const int N = U.intervals(), s = g_.s, n = n_;
  Vec seg = Vec::Zero(n);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < s; ++k) seg += U.h(j) * g_.b[k] * X.col(j * s + k).head(n);
  // The whole orbit's mean (invariant under the shift S).
  Vec mean = Vec::Zero(n), img = seg;
  for (int c = 0; c < field_.fraction(); ++c) {
    mean += img / field_.fraction();
    img = field_.shift().topLeftCorner(n, n) * img;
  }
  double dev = 0;
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < s; ++k)
      dev += U.h(j) * g_.b[k] * (X.col(j * s + k).head(n) - mean).squaredNorm();
  pt.deviation = std::sqrt(dev);
  if (doubled_ && pt.deviation > 0) pt.half_shift = half_shift(U) / pt.deviation;
  // Over the whole orbit: unit i takes the values of the units in its
  // orbit under S on the collocated segment. Each extremum is refined on
  // the polynomial around the best sample.
  const int units = field_.model().units() > 0 ? field_.model().units() : n;
  Vec hi(units), lo(units);
  Vec y(U.dim()), dy(U.dim());
  auto value = [&](int c, double tau) {
    U.eval(g_, tau, y, dy);
    return y[c];
  };
  auto extremum = [&](int c, double sign) {
    int best = 0;
    for (int q = 1; q < X.cols(); ++q)
      if (sign * X(c, q) > sign * X(c, best)) best = q;
    const int j = best / s;
    double v = sign * X(c, best);
    for (int jj = j - 1; jj <= j + 1; ++jj) {
      if (jj < 0 || jj >= N) continue;
      double a = U.tau[jj], b = U.tau[jj + 1];
      const double r = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = b - r * (b - a), x2 = a + r * (b - a);
      double f1 = sign * value(c, x1), f2 = sign * value(c, x2);
      for (int it = 0; it < 40; ++it) {
        if (f1 > f2) {
          b = x2;
          x2 = x1;
          f2 = f1;
          x1 = b - r * (b - a);
          f1 = sign * value(c, x1);
        } else {
          a = x1;
          x1 = x2;
          f1 = f2;
          x2 = a + r * (b - a);
          f2 = sign * value(c, x2);
        }
      }
      v = std::max({v, f1, f2, sign * value(c, U.tau[jj])});
    }
    return sign * v;
  };
  for (int i = 0; i < units; ++i) {
    hi[i] = extremum(i, 1.0);
    lo[i] = extremum(i, -1.0);
  }
  const Mat& S = field_.shift();
  for (int i = 0; i < units; ++i) {
    double h = hi[i], l = lo[i];
    int j = i;
    for (int c = 1; c < field_.fraction(); ++c) {
      int next = j;
      for (int r = 0; r < units; ++r)
        if (S(r, j) != 0) next = r;
      j = next;
      h = std::max(h, hi[j]);
      l = std::min(l, lo[j]);
    }
    pt.amplitude = std::max(pt.amplitude, 0.5 * (h - l));
  }
  return pt;
}

Discrete CycleEngine::expand(const Discrete& V) const {
  const int k = field_.fraction();
  if (k == 1) return V;
  const int N = V.intervals(), s = g_.s;
  Discrete F;
  F.tau.resize(k * N + 1);
  F.x.resize(V.dim(), k * N);
  F.K.resize(V.dim(), k * N * s);
  F.z = V.z;
  Mat Sc = Mat::Identity(V.dim(), V.dim());
  for (int c = 0; c < k; ++c) {
    for (int j = 0; j < N; ++j) F.tau[c * N + j] = (c + V.tau[j]) / k;
    F.x.middleCols(c * N, N) = Sc * V.x;
    F.K.middleCols(c * N * s, N * s) = k * Sc * V.K;
    Sc = field_.shift() * Sc;
  }
  F.tau[k * N] = 1.0;
  return F;
}

int CycleEngine::reduced_intervals() const {
  const int k = field_.fraction();
  return std::max(2, (o_.intervals + k - 1) / k);
}

void CycleEngine::find_symmetry(ConstVecRef x0, double period) {
  const Model& m = field_.model();
  const int u = m.units();
  if (!o_.use_symmetry || u < 2 || m.dim() % u != 0) return;
  std::vector<int> perm(static_cast<std::size_t>(u));
  for (int i = 0; i < u; ++i) perm[static_cast<std::size_t>(i)] = i;
  int best_k = 1;
  Mat best_S;
  std::map<int, Vec> at;  // x(T / k)
  const double tol = 1e-6 * (1.0 + x0.lpNorm<Eigen::Infinity>());
  while (std::next_permutation(perm.begin(), perm.end())) {
    // The order of the permutation: the lcm of its cycle lengths.
    int k = 1;
    std::vector<bool> seen(static_cast<std::size_t>(u), false);
    for (int i = 0; i < u; ++i) {
      if (seen[static_cast<std::size_t>(i)]) continue;
      int len = 0;
      for (int j = i; !seen[static_cast<std::size_t>(j)]; j = perm[static_cast<std::size_t>(j)]) {
        seen[static_cast<std::size_t>(j)] = true;
        ++len;
      }
      k = std::lcm(k, len);
    }
    if (k <= best_k) continue;
    if (!at.count(k)) {
      try {
        auto integ = make_integrator(m, o_.integrator);
        integ->reset(0.0, x0);
        integ->advance(period / k);
        at[k] = integ->state();
      } catch (const NumericalError&) {
        at[k] = Vec::Constant(m.dim(), NAN);
      }
    }
    const Mat S = unit_permutation(m, perm);
    if ((at[k] - S * x0).lpNorm<Eigen::Infinity>() <= tol) {
      best_k = k;
      best_S = S;
    }
  }
  if (best_k > 1) field_.set_symmetry(best_k, best_S);
}

CollocationProfile CycleEngine::profile(const Discrete& V) const {
  const Discrete U = expand(V);
  CollocationProfile p;
  p.degree = g_.s;
  p.mesh = U.tau;
  p.values = U.x;
  p.slopes = U.K;
  p.period = U.z[kT];
  p.parameter = U.z[kP];
  return p;
}

Discrete CycleEngine::from_profile(const CollocationProfile& p) const {
  if (p.degree != g_.s)
    throw InputError(fmt::format("the orbit has collocation degree {}, the options {}", p.degree,
                                 g_.s));
  Discrete U;
  U.tau = p.mesh;
  U.x = p.values;
  U.K = p.slopes;
  U.z = Vec(2);
  U.z[kT] = p.period;
  U.z[kP] = p.parameter;
  return U;
}

Discrete CycleEngine::sample_orbit(ConstVecRef x0, double period, const Vec& tau) {
  const int N = static_cast<int>(tau.size()) - 1, s = g_.s;
  Discrete U;
  U.tau = tau;
  U.x.resize(n_, N);
  U.K.resize(n_, N * s);
  U.z = Vec(2);
  U.z[kT] = period;
  U.z[kP] = field_.model().parameter(field_.parameter());
  auto integ = make_integrator(field_.model(), o_.integrator);
  integ->reset(0.0, x0);
  Vec f(n_);
  const double span = period / field_.fraction();
  for (int j = 0; j < N; ++j) {
    if (j > 0) integ->advance(tau[j] * span);
    U.x.col(j) = integ->state();
    for (int k = 0; k < s; ++k) {
      integ->advance((tau[j] + g_.c[k] * (tau[j + 1] - tau[j])) * span);
      field_.model().rhs(0.0, integ->state(), f);
      U.K.col(j * s + k) = span * f;
    }
  }
  return U;
}

void CycleEngine::run_from_orbit(ConstVecRef x0, double period, CycleBranch& br) {
  br.intervals = o_.intervals;
  br.degree = o_.degree;
  find_symmetry(x0, period);
  Discrete U;
  try {
    U = sample_orbit(x0, period, uniform_mesh(reduced_intervals()));
    for (int pass = 0; o_.adapt_mesh && pass < 2; ++pass)
      U = sample_orbit(x0, period, adapted_mesh(g_, U, n_, field_.shift()));
  } catch (const NumericalError& e) {
    br.failed = true;
    br.status = std::string("the start orbit could not be sampled: ") + e.what();
    return;
  }
  const Mat Xref = stages(U), Kref = U.K;
  const double p = p0_;
  const Rows rows = {phase_lin(U, Xref, Kref), fix_lin(2, kP, p)};
  int its = 0;
  double res = 0;
  if (!correct(U, rows, nullptr, scratch_, its, res)) {
    br.failed = true;
    br.status = "the collocation problem did not converge at the start orbit";
    return;
  }
  CollocationJacobian J;
  if (!J.factor(field_, g_, U)) {
    br.failed = true;
    br.status = "no collocation Jacobian at the start orbit";
    return;
  }
  ++factorizations_;
  Discrete e = U.zero_like();
  e.z[kP] = dir_;
  auto t = tangent(U, U.K, e, J);
  if (!t) {
    br.failed = true;
    br.status = "no tangent at the start (singular collocation Jacobian)";
    return;
  }
  run(std::move(U), std::move(*t), std::move(J), br, "EP", true);
}

std::optional<CycleEngine::Probe> CycleEngine::probe(const Discrete& Ua, const Discrete& ta,
                                                     const CollocationJacobian& Ja, double s,
                                                     bool with_floquet) {
  Probe pr;
  pr.U = Ua;
  pr.U.axpy(s, ta);
  const Mat Xref = stages(Ua);
  const Rows rows = {phase_lin(Ua, Xref, Ua.K), arc_lin(Ua, ta, s)};
  int its = 0;
  double res = 0;
  if (!correct(pr.U, rows, &Ja, scratch_, its, res)) return std::nullopt;
  CollocationJacobian J;
  if (!J.factor(field_, g_, pr.U)) return std::nullopt;
  ++factorizations_;
  auto t = tangent(pr.U, Ua.K, ta, J);
  if (!t) return std::nullopt;
  pr.t = std::move(*t);
  pr.pt = describe(pr.U, pr.t, its, res);
  if (with_floquet && !floquet(pr.U, J, pr.pt)) return std::nullopt;
  return pr;
}

std::optional<double> CycleEngine::corrected_parameter(const Discrete& Ua, const Discrete& ta,
                                                      const CollocationJacobian& Ja, double s) {
  Discrete U = Ua;
  U.axpy(s, ta);
  const Mat Xref = stages(Ua);
  const Rows rows = {phase_lin(Ua, Xref, Ua.K), arc_lin(Ua, ta, s)};
  int its = 0;
  double res = 0;
  if (!correct(U, rows, &Ja, scratch_, its, res)) return std::nullopt;
  return U.z[kP];
}

std::optional<CycleEngine::Probe> CycleEngine::probe_fixed(const Discrete& Ua, const Discrete& ta,
                                                           const CollocationJacobian& Ja,
                                                           double s_guess, int index,
                                                           double value) {
  Probe pr;
  pr.U = Ua;
  pr.U.axpy(s_guess, ta);
  const Mat Xref = stages(Ua);
  const Rows rows = {phase_lin(Ua, Xref, Ua.K), fix_lin(2, index, value)};
  int its = 0;
  double res = 0;
  if (!correct(pr.U, rows, &Ja, scratch_, its, res)) return std::nullopt;
  pr.U.z[index] = value;  // exactly, not to the Newton tolerance
  CollocationJacobian J;
  if (!J.factor(field_, g_, pr.U)) return std::nullopt;
  ++factorizations_;
  auto t = tangent(pr.U, Ua.K, ta, J);
  if (!t) return std::nullopt;
  pr.t = std::move(*t);
  pr.pt = describe(pr.U, pr.t, its, res);
  if (!floquet(pr.U, J, pr.pt)) return std::nullopt;
  return pr;
}

void CycleEngine::detect(const Discrete& Ua, const Discrete& ta, const CollocationJacobian& Ja,
                         const CyclePoint& a, const CyclePoint& b, double s_b, CycleBranch& br,
                         std::vector<std::pair<double, CycleSpecialPoint>>& found) {
  const double xtol = 1e-12 * std::max(1.0, s_b);
  auto make = [&](const std::string& type, Probe& pr, std::complex<double> crit, double dist,
                  double tol, int mult) {
    CycleSpecialPoint sp;
    sp.type = type;
    sp.point = pr.pt;
    sp.point.type = type;
    sp.critical = crit;
    sp.distance = dist;
    sp.tolerance = tol;
    sp.multiplicity = mult;
    sp.orbit = profile(pr.U);
    sp.tangent = profile(pr.t);
    found.emplace_back(dot(difference(pr.U, Ua), ta), std::move(sp));
  };

  // Fold: the tangent's parameter component changes sign.
  bool fold = false;
  const double fold_tol =
      10.0 * std::sqrt(std::max({a.floquet.trivial_distance, b.floquet.trivial_distance, 1e-16}));
  if ((a.tangent_p > 0) != (b.tangent_p > 0)) {
    // The parameter's turning point: the extremum of p along the arclength,
    // by Brent's parabolic search on corrected points alone (the fold's p
    // is insensitive to the arclength there, so 1e-9 of the step is plenty).
    const double sign = a.tangent_p > 0 ? -1.0 : 1.0;  // maximise p if it rose
    auto f = [&](double s) -> std::optional<double> {
      auto p = corrected_parameter(Ua, ta, Ja, s);
      if (!p) return std::nullopt;
      return sign * *p;
    };
    const auto root = brent_minimize(f, 0.0, s_b, 1e-9 * s_b);
    std::optional<Probe> pr;
    if (root) pr = probe(Ua, ta, Ja, *root, true);
    if (pr) {
      fold = true;
      const auto mu = nearest_one(pr->pt.floquet);
      // Two multipliers meet at 1 (a Jordan block): each is as accurate as
      // the square root of the trivial one's error.
      // (the trivial one's error at the regular points either side).
      const double tol = fold_tol;
      const double dist = std::abs(mu - 1.0);
      if (dist <= tol && tol <= kMaxFoldTolerance)
        make("LPC", *pr, mu, dist, tol, 1);
      else if (tol > kMaxFoldTolerance)
        br.notes.push_back(fmt::format(
            "fold near {} = {:.10g} not reported: the multipliers there are resolved only to {:.1e}",
            o_.base.parameter, pr->pt.p, tol));
      else
        br.notes.push_back(fmt::format(
            "fold near {} = {:.10g} not reported: no multiplier within {:.1e} of 1 (closest {:.3e})",
            o_.base.parameter, pr->pt.p, tol, dist));
    } else {
      br.notes.push_back(fmt::format("a fold between {} = {:.10g} and {:.10g} could not be located",
                                     o_.base.parameter, a.p, b.p));
    }
  }

  // Multipliers through the unit circle: the r-th largest nontrivial
  // log-modulus changes sign for each rank r between the two counts.
  if (a.outside != b.outside) {
    const int lo = std::min(a.outside, b.outside), hi = std::max(a.outside, b.outside);
    const auto la = nontrivial_logs(a.floquet, a.period), lb = nontrivial_logs(b.floquet, b.period);
    for (int r = lo; r < hi; ++r) {
      if (r >= static_cast<int>(la.size())) break;
      const double fa = la[static_cast<std::size_t>(r)], fb = lb[static_cast<std::size_t>(r)];
      auto f = [&](double s) -> std::optional<double> {
        auto pr = probe(Ua, ta, Ja, s, true);
        if (!pr) return std::nullopt;
        const auto l = nontrivial_logs(pr->pt.floquet, pr->pt.period);
        return l[static_cast<std::size_t>(r)];
      };
      const auto root = illinois(f, 0.0, fa, s_b, fb, xtol, 1e-14);
      std::optional<Probe> pr;
      if (root) pr = probe(Ua, ta, Ja, *root, true);
      if (!pr) {
        br.notes.push_back(fmt::format(
            "a multiplier crossing between {} = {:.10g} and {:.10g} could not be located",
            o_.base.parameter, a.p, b.p));
        continue;
      }
      const auto& fl = pr->pt.floquet;
      const auto mu = nontrivial_at(fl, r);
      const double band = std::max(o_.unit_band, 10.0 * fl.trivial_distance);
      const double dist = std::abs(std::abs(mu) - 1.0);
      const bool complex = std::abs(mu.imag()) > 1e-6 * std::abs(mu);
      std::string type = complex ? "NS" : mu.real() < 0 ? "PD" : "BPC";
      if (complex) ++r;  // its conjugate has the next rank
      // The fold's own multipliers (a Jordan pair at 1 that rounding may
      // split into a complex pair).
      if (fold && std::abs(mu - 1.0) <= fold_tol) continue;
      int mult = 0;
      for (double l : nontrivial_logs(fl, pr->pt.period))
        if (std::abs(l) <= band) ++mult;
      if (complex) mult /= 2;
      if (dist <= band && band <= kMaxCrossingTolerance)
        make(type, *pr, mu, dist, band, std::max(1, mult));
      else
        br.notes.push_back(fmt::format(
            "{} candidate near {} = {:.10g} not reported: |mu| - 1 = {:.3e} exceeds {:.1e}", type,
            o_.base.parameter, pr->pt.p, std::abs(mu) - 1.0, band));
    }
  }

  // Requested parameter values.
  for (double v : o_.at) {
    if (!((a.p - v) * (b.p - v) < 0 || b.p == v)) continue;
    const double s_lin = s_b * (v - a.p) / (b.p - a.p);
    auto pr = probe_fixed(Ua, ta, Ja, s_lin, kP, v);
    if (!pr) {
      br.notes.push_back(fmt::format("no point at {} = {:.10g}", o_.base.parameter, v));
      continue;
    }
    const auto& fl = pr->pt.floquet;
    make("UZ", *pr, fl.leading >= 0 ? fl.multipliers[fl.leading] : std::complex<double>(NAN, NAN),
         pr->pt.residual, o_.tolerance, 1);
  }
  std::sort(found.begin(), found.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
}

bool CycleEngine::hopf_end(const std::vector<CyclePoint>& pts, CycleBranch& br) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  const CyclePoint& c = pts[n - 1];
  if (!(c.deviation < o_.end_amplitude * (1.0 + c.x0.lpNorm<Eigen::Infinity>()))) return false;
  const CyclePoint& b = pts[n - 2];
  const CyclePoint& a = pts[n - 3];
  if (!(c.deviation < b.deviation && b.deviation < a.deviation)) return false;
  // Near a Hopf point p and T are smooth in the squared amplitude:
  // quadratic extrapolation to zero deviation.
  const double u[3] = {a.deviation * a.deviation, b.deviation * b.deviation,
                       c.deviation * c.deviation};
  auto extrapolate = [&](double ya, double yb, double yc) {
    return extrapolate_to_zero(u, {ya, yb, yc});
  };
  CycleHopfEnd end;
  end.p_extrapolated = extrapolate(a.p, b.p, c.p);
  end.period_extrapolated = extrapolate(a.period, b.period, c.period);
  // The equilibrium at the cycle's centre and its Hopf point.
  Vec mean = c.x0;
  // The orbit's mean is a better guess for the equilibrium than a point of it.
  auto hp = locate_hopf(field_.model(), o_.base.parameter, mean, end.p_extrapolated,
                        2.0 * std::numbers::pi / end.period_extrapolated,
                        1e-4 * sigma_);
  if (!hp) {
    br.notes.push_back(fmt::format("no Hopf point found next to the end near {} = {:.10g}",
                                   o_.base.parameter, end.p_extrapolated));
    return false;
  }
  end.hopf = *hp;
  const SymmetryInfo sym = symmetry_of(field_.model(), hp->point.x, 1e-6);
  end.pattern = sym.pattern;
  end.pattern_copies = static_cast<int>(sym.copies);
  CyclePoint last;
  last.p = hp->point.p;
  last.period = 2.0 * std::numbers::pi / hp->omega;
  last.x0 = hp->point.x;
  last.type = "H";  // an equilibrium: no multipliers of its own
  last.tangent_p = c.tangent_p;
  br.points.push_back(last);
  br.hopf_end = end;
  br.completed = true;
  br.status = fmt::format(
      "the cycle shrank onto the equilibrium{} at its Hopf point {} = {:.10g} "
      "(period -> 2 pi / omega = {:.10g}; branch extrapolated to {:.10g}, period {:.10g})",
      sym.pattern.empty() ? "" : " (pattern " + sym.pattern + ")", o_.base.parameter,
      hp->point.p, last.period, end.p_extrapolated, end.period_extrapolated);
  return true;
}

double CycleEngine::half_shift(const Discrete& U) const {
  // Gauss quadrature over the first half of the period (k = 1 on a doubled
  // branch: the whole period is collocated), the second half evaluated on
  // the collocation polynomials.
  const Mat X = stages(U);
  const int N = U.intervals(), s = g_.s;
  Vec y(U.dim()), dy(U.dim());
  double sum = 0;
  for (int j = 0; j < N && U.tau[j] < 0.5; ++j) {
    const double a = U.tau[j], b = std::min(U.tau[j + 1], 0.5);
    for (int k = 0; k < s; ++k) {
      const double tau = a + g_.c[k] * (b - a);
      U.eval(g_, tau, y, dy);
      Vec first = y.head(n_);
      U.eval(g_, tau + 0.5, y, dy);
      sum += (b - a) * g_.b[k] * (y.head(n_) - first).squaredNorm();
    }
  }
  // Twice the half-period integral: the norm over the whole period.
  return std::sqrt(2.0 * sum);
}

bool CycleEngine::doubling_end(const std::vector<CyclePoint>& pts, CycleBranch& br) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  const CyclePoint& a = pts[n - 3];
  const CyclePoint& b = pts[n - 2];
  const CyclePoint& c = pts[n - 1];
  if (!(c.half_shift < kDoublingEnd && c.half_shift < b.half_shift &&
        b.half_shift < a.half_shift))
    return false;
  // Near the period doubling p and T are smooth in the squared half shift:
  // quadratic extrapolation to zero, as at a Hopf end.
  const double u[3] = {a.half_shift * a.half_shift, b.half_shift * b.half_shift,
                       c.half_shift * c.half_shift};
  auto extrapolate = [&](double ya, double yb, double yc) {
    return extrapolate_to_zero(u, {ya, yb, yc});
  };
  CycleDoublingEnd end;
  end.p_extrapolated = extrapolate(a.p, b.p, c.p);
  end.period_extrapolated = 0.5 * extrapolate(a.period, b.period, c.period);
  end.half_shift = c.half_shift;
  end.multiplier_distance = std::abs(nearest_one(c.floquet) - 1.0);
  br.doubling_end = end;
  br.completed = true;
  br.status = fmt::format(
      "the doubled cycle rejoined a primary branch (its two halves one orbit traversed twice) at "
      "{} = {:.10g}, at a period doubling of that branch (period {:.10g})",
      o_.base.parameter, end.p_extrapolated, end.period_extrapolated);
  return true;
}

int CycleEngine::wanted_intervals(const CyclePoint& pt, int intervals) const {
  const int k = field_.fraction();
  const int lo = reduced_intervals(), hi = std::max(lo, o_.max_intervals / k);
  // The local error falls as h^(2s) or so: 1.5 times the intervals gains
  // more than a factor 10, so refining above the tolerance and coarsening
  // below a 200th of it does not oscillate.
  if (pt.local_error > o_.mesh_tolerance && intervals < hi)
    return std::min(hi, (3 * intervals + 1) / 2);
  if (pt.local_error < o_.mesh_tolerance / 200 && intervals > lo)
    return std::max(lo, (2 * intervals) / 3);
  return intervals;
}

bool CycleEngine::refine(Discrete& U, Discrete& t, CollocationJacobian& J, CyclePoint& pt, int M) {
  const int N = U.intervals();
  if (M == N) return false;
  const Vec tau = adapted_mesh(g_, U, n_, field_.shift(), M);
  Discrete V = remesh(g_, U, tau);
  Discrete tv = remesh(g_, t, tau);
  const Mat Xref = stages(V), Kref = V.K;
  const double p = U.z[kP];
  const Rows rows = {phase_lin(V, Xref, Kref), fix_lin(2, kP, p)};
  int its = 0;
  double res = 0;
  if (!correct(V, rows, nullptr, scratch_, its, res)) return false;
  V.z[kP] = p;
  CollocationJacobian JV;
  if (!JV.factor(field_, g_, V)) return false;
  ++factorizations_;
  auto tn = tangent(V, V.K, tv, JV);
  if (!tn) return false;
  CyclePoint q = describe(V, *tn, its, res);
  if (!floquet(V, JV, q)) return false;
  q.type = pt.type;
  U = std::move(V);
  t = std::move(*tn);
  J = std::move(JV);
  pt = q;
  return true;
}

void CycleEngine::run(Discrete U, Discrete t, CollocationJacobian J, CycleBranch& br,
                      const std::string& first_type, bool push_first) {
  br.intervals = U.intervals();
  br.degree = g_.s;
  br.symmetry_order = field_.fraction();
  CyclePoint pa = describe(U, t, 0, 0.0);
  {
    Residual r;
    if (collocation_residual(field_, g_, U, r)) pa.residual = r.max_abs();
  }
  if (!floquet(U, J, pa)) {
    br.failed = true;
    br.status = "no Floquet multipliers at the start";
    return;
  }
  pa.type = first_type;
  for (int M = wanted_intervals(pa, U.intervals()); M > U.intervals();
       M = wanted_intervals(pa, U.intervals()))
    if (!refine(U, t, J, pa, M)) break;
  if (push_first) br.points.push_back(pa);
  const double ds_max = o_.base.ds_max > 0 ? o_.base.ds_max : kRangeArclength / 20.0;
  const double ds_min = o_.base.ds_min > 0 ? o_.base.ds_min : ds_max * 1e-7;
  double ds = std::min(o_.base.ds > 0 ? o_.base.ds : kRangeArclength / 200.0, ds_max);
  const double span = std::abs(o_.base.target - p0_);
  const double p_min = std::isnan(o_.base.p_min) ? std::min(p0_, o_.base.target) - span : o_.base.p_min;
  const double p_max = std::isnan(o_.base.p_max) ? std::max(p0_, o_.base.target) + span : o_.base.p_max;
  const double cos_turn = std::cos(o_.base.max_turn);
  const double target = o_.base.target;
  Discrete t_prev;
  double s_prev = 0;
  bool curved = false;
  auto finish = [&]() {
    br.factorizations = factorizations_;
    br.intervals = U.intervals();
    br.last = profile(U);
  };

  ProgressShare share(p0_, target, o_.base.progress);
  while (static_cast<int>(br.points.size()) < o_.base.max_points) {
    share.at(pa.p);
    if (ds < ds_min) {
      br.status = fmt::format("step size fell below {:.3g} at {} = {:.10g}", ds_min,
                              o_.base.parameter, pa.p);
      br.failed = true;
      return finish();
    }
    if (pa.p < p_min || pa.p > p_max) {
      br.status = fmt::format("the branch left the window [{:.10g}, {:.10g}] at {} = {:.10g}", p_min,
                              p_max, o_.base.parameter, pa.p);
      return finish();
    }
    const double tp = t.z[kP];
    const bool last = tp * dir_ > 0 && (pa.p + ds * tp - target) * dir_ >= 0;
    const double step = last ? (target - pa.p) / tp : ds;
    Discrete Ub = U;
    Ub.axpy(step, t);
    // Second order: the tangent's turn over the last step estimates the
    // branch's curvature.
    if (curved && !last) Ub.axpy(0.5 * step * step / s_prev, difference(t, t_prev));
    const Discrete pred = Ub;
    const Mat Xref = stages(U);
    const Rows rows = {phase_lin(U, Xref, U.K),
                       last ? fix_lin(2, kP, target) : arc_lin(U, t, step)};
    int its = 0;
    double res = 0;
    bool ok = correct(Ub, rows, &J, scratch_, its, res);
    if (last && ok) Ub.z[kP] = target;
    // A corrector that moved far from its predictor has jumped to another
    // branch (the predictor error of a smooth branch is O(ds^2)).
    const double corr = ok ? norm(difference(Ub, pred)) / step : INFINITY;
    ok = ok && corr <= kMaxCorrection;
    CollocationJacobian Jb;
    ok = ok && Jb.factor(field_, g_, Ub);
    if (ok) ++factorizations_;
    std::optional<Discrete> tb;
    if (ok) tb = tangent(Ub, Ub.K, t, Jb);
    ok = ok && tb && dot(*tb, t) >= cos_turn;
    CyclePoint pb;
    if (ok) {
      pb = describe(Ub, *tb, its, res);
      ok = floquet(Ub, Jb, pb);
    }
    if (!ok) {
      ds = 0.5 * step;
      continue;
    }
    // Too coarse a mesh for the accuracy asked: refine at the base point
    // and take the step again.
    if (const int M = wanted_intervals(pb, U.intervals()); M > U.intervals()) {
      CyclePoint q = pa;
      if (refine(U, t, J, q, M)) {
        pa = q;
        curved = false;
        if (!br.points.empty() && br.points.back().p == q.p) br.points.back() = q;
        br.intervals = U.intervals();
        continue;
      }
    }
    // At the most intervals allowed the orbit is no longer resolved: the
    // branch ends here (typically its period grows without bound towards a
    // homoclinic or heteroclinic orbit).
    if (pb.local_error > 100.0 * o_.mesh_tolerance &&
        U.intervals() * field_.fraction() >= o_.max_intervals - field_.fraction()) {
      br.status = fmt::format(
          "stopped at {} = {:.10g} (period {:.6g}): {} mesh intervals no longer resolve the orbit "
          "(local error {:.1e}); a period that grows without bound approaches a homoclinic or "
          "heteroclinic orbit (--max-period ends such a branch)",
          o_.base.parameter, pa.p, pa.period, U.intervals() * field_.fraction(), pb.local_error);
      return finish();
    }
    // (Two points in a row: next to a fold one point's may be that far off.)
    if (pb.floquet.trivial_distance > kMaxTrivialError &&
        pa.floquet.trivial_distance > kMaxTrivialError) {
      const auto& fl = pb.floquet;
      br.status = fmt::format(
          "stopped at {} = {:.10g} (period {:.6g}): the Floquet multipliers are no longer resolved "
          "(|mu_trivial - 1| = {:.1e} next to |mu| = {:.1e}); a period that grows without bound "
          "approaches a homoclinic or heteroclinic orbit (--max-period ends such a branch)",
          o_.base.parameter, pa.p, pa.period, fl.trivial_distance,
          fl.modulus.size() ? fl.modulus[0] : NAN);
      return finish();
    }
    const double s_b = dot(difference(Ub, U), t);

    // The period limit ends the branch on a point with exactly that period.
    if (pb.period > o_.max_period) {
      const double s_guess = s_b * (o_.max_period - pa.period) / (pb.period - pa.period);
      auto pr = probe_fixed(U, t, J, s_guess, kT, o_.max_period);
      if (pr) {
        std::vector<std::pair<double, CycleSpecialPoint>> found;
        detect(U, t, J, pa, pr->pt, dot(difference(pr->U, U), t), br, found);
        for (auto& [s, sp] : found) {
          br.points.push_back(sp.point);
          br.special.push_back(std::move(sp));
        }
        pr->pt.type = "EP";
        br.points.push_back(pr->pt);
        ++br.steps;
        br.completed = true;
        br.status = fmt::format("the period reached {:.10g} at {} = {:.10g}", o_.max_period,
                                o_.base.parameter, pr->pt.p);
        U = pr->U;
        return finish();
      }
      ds = 0.5 * step;
      continue;
    }

    std::vector<std::pair<double, CycleSpecialPoint>> found;
    detect(U, t, J, pa, pb, s_b, br, found);
    for (auto& [s, sp] : found) {
      br.points.push_back(sp.point);
      br.special.push_back(std::move(sp));
    }
    ++br.steps;
    if (last) {
      pb.type = "EP";
      br.points.push_back(pb);
      br.completed = true;
      br.status = "reached target";
      U = std::move(Ub);
      return finish();
    }
    br.points.push_back(pb);
    if (hopf_end(br.points, br) || (doubled_ && doubling_end(br.points, br))) {
      U = std::move(Ub);
      return finish();
    }

    const bool shrinking = pb.deviation < pa.deviation;
    const double half_shift_before = pa.half_shift;
    U = std::move(Ub);
    t_prev = std::move(t);
    s_prev = s_b;
    curved = s_b > 0;
    t = std::move(*tb);
    J = std::move(Jb);
    pa = pb;
    if (const int M = wanted_intervals(pa, U.intervals()); M < U.intervals()) {
      CyclePoint q = pa;
      if (refine(U, t, J, q, M) && q.local_error <= o_.mesh_tolerance) {
        pa = q;
        curved = false;
      }
    } else if (o_.adapt_mesh && mesh_imbalance(g_, U, n_, field_.shift()) > kMeshImbalance) {
      const Vec tau = adapted_mesh(g_, U, n_, field_.shift());
      U = remesh(g_, U, tau);
      t = remesh(g_, t, tau);
      t_prev = remesh(g_, t_prev, tau);
      t.axpy(1.0 / norm(t) - 1.0, t);
      if (!J.factor(field_, g_, U)) {
        br.failed = true;
        br.status = fmt::format("no collocation Jacobian after adapting the mesh at {} = {:.10g}",
                                o_.base.parameter, pa.p);
        return finish();
      }
      ++factorizations_;
    }
    // The predictor's error grows as the step cubed (squared for the first,
    // straight one): aim at a corrector displacement of kTargetCorrection
    // times the step.
    ds = step * std::clamp(std::sqrt(kTargetCorrection / std::max(corr, 1e-12)), 0.5, 1.6);
    if (4 * its >= 3 * o_.max_iterations) ds = std::min(ds, 0.7 * step);
    ds = std::min(ds, ds_max);
    // Towards a Hopf point the deviation is the arclength's main part: halve
    // it at most per step so the branch is not stepped across its end.
    if (shrinking) ds = std::min(ds, 0.5 * pa.deviation);
    // Towards the period doubling where a doubled branch rejoins its primary,
    // the half shift falls linearly in arclength: approach it geometrically,
    // each step covering a fixed share of the estimated remaining arclength.
    if (doubled_ && pa.half_shift < half_shift_before && s_prev > 0)
      ds = std::min(ds, 0.6 * pa.half_shift * s_prev / (half_shift_before - pa.half_shift));
  }
  br.status = fmt::format("stopped after {} points at {} = {:.10g}", o_.base.max_points,
                          o_.base.parameter, pa.p);
  finish();
}

namespace {

// The cyclic permutation of the units (unit i -> i + 1) acting on a state.
Eigen::MatrixXcd unit_shift(const Model& m) {
  const int n = m.dim(), u = m.units();
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(n, n);
  const int per = n / u;
  for (int v = 0; v < per; ++v)
    for (int i = 0; i < u; ++i) S(v * u + (i + 1) % u, v * u + i) = 1.0;
  return S;
}

}  // namespace

void CycleEngine::run_from_hopf(const SpecialPoint& hopf, CycleBranch& br) {
  br.intervals = o_.intervals;
  br.degree = o_.degree;
  const double pH = hopf.point.p;
  Vec z(2);
  z[kT] = 2.0 * std::numbers::pi / hopf.omega;
  z[kP] = pH;
  if (!field_.prepare(z)) {
    br.failed = true;
    br.status = fmt::format("{} = {} is not a valid parameter value", o_.base.parameter, pH);
    return;
  }
  const Model& m = field_.model();
  const Vec& xH = hopf.point.x;
  Mat Jm(n_, n_);
  m.jacobian(0.0, xH, Jm);
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(Jm.cast<std::complex<double>>(), true);
  // The critical eigenvalues with positive imaginary part, closest first.
  std::vector<int> idx;
  for (int k = 0; k < n_; ++k)
    if (es.eigenvalues()[k].imag() > 0) idx.push_back(k);
  const std::complex<double> iw(0.0, hopf.omega);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    return std::abs(es.eigenvalues()[a] - iw) < std::abs(es.eigenvalues()[b] - iw);
  });
  if (idx.empty()) {
    br.failed = true;
    br.status = "no critical pair at the Hopf point";
    return;
  }
  const int mult = std::min<int>(std::max(1, hopf.multiplicity), static_cast<int>(idx.size()));
  Eigen::MatrixXcd V(n_, mult);
  for (int k = 0; k < mult; ++k) V.col(k) = es.eigenvectors().col(idx[static_cast<std::size_t>(k)]);
  Eigen::VectorXcd q = V.col(0);
  if (mult >= 2 && m.units() >= 2 && n_ % m.units() == 0) {
    // The permutation restricted to the critical eigenspace; its eigenvector
    // for exp(2πi/N) gives the wave that travels from unit i to unit i + 1.
    const Eigen::MatrixXcd S = V.colPivHouseholderQr().solve(unit_shift(m) * V);
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> ss(S, true);
    const std::complex<double> target = std::polar(1.0, 2.0 * std::numbers::pi / m.units());
    int best = 0;
    for (int k = 1; k < mult; ++k)
      if (std::abs(ss.eigenvalues()[k] - target) < std::abs(ss.eigenvalues()[best] - target)) best = k;
    q = V * ss.eigenvectors().col(best);
    // The wave x(t + T/N) = S x(t): one N-th of it is collocated.
    if (o_.use_symmetry) {
      std::vector<int> perm(static_cast<std::size_t>(m.units()));
      for (int i = 0; i < m.units(); ++i) perm[static_cast<std::size_t>(i)] = (i + 1) % m.units();
      field_.set_symmetry(m.units(), unit_permutation(m, perm));
    }
  }
  q /= q.norm();
  z[kT] = 2.0 * std::numbers::pi / es.eigenvalues()[idx[0]].imag();
  const int N = reduced_intervals(), s = g_.s;
  const Vec tau = uniform_mesh(N);
  const double frac = 1.0 / field_.fraction();
  Discrete U0;
  U0.tau = tau;
  U0.x = xH.replicate(1, N);
  U0.K = Mat::Zero(n_, N * s);
  U0.z = z;
  Discrete dir = U0.zero_like();
  const std::complex<double> I(0.0, 1.0);
  const std::complex<double> w = 2.0 * std::numbers::pi * I * frac;
  auto wave = [&](double t) { return Vec((std::exp(w * t) * q).real()); };
  auto dwave = [&](double t) { return Vec((w * std::exp(w * t) * q).real()); };
  for (int j = 0; j < N; ++j) {
    dir.x.col(j) = wave(tau[j]);
    for (int k = 0; k < s; ++k) dir.K.col(j * s + k) = dwave(tau[j] + g_.c[k] * (tau[j + 1] - tau[j]));
  }
  dir.axpy(1.0 / norm(dir) - 1.0, dir);
  CollocationJacobian J0;
  if (J0.factor(field_, g_, U0)) ++factorizations_;
  CyclePoint first = describe(U0, dir, 0, 0.0);
  if (floquet(U0, J0, first)) {
    first.type = "EP";
    br.points.push_back(first);
  }
  start_along(U0, dir, stages(U0), dir.K, br);
}

void CycleEngine::start_along(const Discrete& U0, const Discrete& dir, const Mat& Xref,
                              const Mat& Kref, CycleBranch& br) {
  double ds = std::min(o_.base.ds > 0 ? o_.base.ds : kRangeArclength / 200.0,
                       o_.base.ds_max > 0 ? o_.base.ds_max : kRangeArclength / 20.0);
  for (int attempt = 0; attempt < 12; ++attempt, ds *= 0.5) {
    Discrete U = U0;
    U.axpy(ds, dir);
    const Rows rows = {phase_lin(U0, Xref, Kref), arc_lin(U0, dir, ds)};
    int its = 0;
    double res = 0;
    // The start is singular (a branch point): Newton at the predicted point.
    if (!correct(U, rows, nullptr, scratch_, its, res)) continue;
    CollocationJacobian J;
    if (!J.factor(field_, g_, U)) continue;
    ++factorizations_;
    auto t = tangent(U, U.K, dir, J);
    if (!t) continue;
    run(std::move(U), std::move(*t), std::move(J), br, "", true);
    return;
  }
  br.failed = true;
  br.status = "the new branch could not be started (no corrector convergence next to the start)";
  br.factorizations = factorizations_;
}

void CycleEngine::run_from_period_doubling(const CycleSpecialPoint& sp, int direction,
                                           CycleBranch& br) {
  doubled_ = true;
  const Discrete U = from_profile(sp.orbit);
  const int N = U.intervals(), s = g_.s, d = n_;
  CollocationJacobian J;
  if (!J.factor(field_, g_, U)) {
    br.failed = true;
    br.status = "no collocation Jacobian at the period doubling";
    return;
  }
  ++factorizations_;
  // The eigenfunction of the multiplier -1: the antiperiodic solution of the
  // linearised problem, by inverse iteration on the chain with x_N = -x_0.
  CyclicChain chain;
  if (!chain.factor(J.steps(), {}, -Mat::Identity(d, d))) {
    br.failed = true;
    br.status = "the antiperiodic problem could not be factored";
    return;
  }
  // A fixed stream of the toolkit's generator: the start of the iteration,
  // and so the branch, is the same on every platform.
  Random rng(kSwitchSeed, {1});
  Mat w(d, N), v;
  for (Eigen::Index k = 0; k < w.size(); ++k) w.data()[k] = rng.normal();
  Vec znone;
  const std::vector<Mat> noC(static_cast<std::size_t>(N), Mat(0, d));
  for (int it = 0; it < 3; ++it) {
    if (!chain.solve(w, noC, Mat(0, 0), Vec(0), v, znone, true)) {
      br.failed = true;
      br.status = "no eigenfunction at the period doubling";
      return;
    }
    v /= v.lpNorm<Eigen::Infinity>();
    w = v;
  }
  // The doubled orbit (two traversals on the doubled mesh) and the direction
  // of the new branch: the eigenfunction, negated on the second traversal.
  Discrete U2;
  U2.tau.resize(2 * N + 1);
  for (int j = 0; j <= N; ++j) {
    U2.tau[j] = 0.5 * U.tau[j];
    U2.tau[N + j] = 0.5 + 0.5 * U.tau[j];
  }
  U2.x.resize(d, 2 * N);
  U2.x << U.x, U.x;
  U2.K.resize(d, 2 * N * s);
  U2.K << 2.0 * U.K, 2.0 * U.K;
  U2.z = U.z;
  U2.z[kT] = 2.0 * U.z[kT];
  Discrete phi = U2.zero_like();
  for (int j = 0; j < N; ++j) {
    const Vec Kv = J.stage_map(j) * v.col(j);
    phi.x.col(j) = v.col(j);
    phi.x.col(N + j) = -v.col(j);
    for (int k = 0; k < s; ++k) {
      phi.K.col(j * s + k) = 2.0 * Kv.segment(k * d, d);
      phi.K.col((N + j) * s + k) = -2.0 * Kv.segment(k * d, d);
    }
  }
  phi.axpy(direction / norm(phi) - 1.0, phi);
  CollocationJacobian J2;
  if (J2.factor(field_, g_, U2)) ++factorizations_;
  CyclePoint first = describe(U2, phi, 0, 0.0);
  if (floquet(U2, J2, first)) {
    first.type = "EP";
    br.points.push_back(first);
  }
  start_along(U2, phi, stages(U2), U2.K, br);
}

void CycleEngine::run_from_branch_point(const CycleSpecialPoint& sp, int direction,
                                        CycleBranch& br) {
  const Discrete U = from_profile(sp.orbit);
  Discrete tb = from_profile(sp.tangent);
  tb.z[kT] = sp.tangent.period;
  tb.z[kP] = sp.tangent.parameter;
  CollocationJacobian J;
  if (!J.factor(field_, g_, U)) {
    br.failed = true;
    br.status = "no collocation Jacobian at the branch point";
    return;
  }
  ++factorizations_;
  // The second null vector of the (singular) extended Jacobian: inverse
  // iteration with the phase condition and orthogonality to the branch's
  // own tangent as side rows.
  Random rng(kSwitchSeed, {2});
  Residual r;
  r.stage.resize(n_, U.K.cols());
  r.step.resize(n_, U.intervals());
  for (Eigen::Index k = 0; k < r.stage.size(); ++k) r.stage.data()[k] = rng.normal();
  for (Eigen::Index k = 0; k < r.step.size(); ++k) r.step.data()[k] = rng.normal();
  auto rows = evaluate({phase_lin(U, stages(U), U.K), arc_lin(U, tb, 0.0)}, U);
  rows[0].value = 0.0;
  rows[1].value = 0.0;
  Discrete phi;
  for (int it = 0; it < 2; ++it) {
    if (!J.solve(r, rows, phi, true)) {
      br.failed = true;
      br.status = "no second direction at the branch point";
      return;
    }
    phi.axpy(-dot(phi, tb) / dot(tb, tb), tb);
    phi.axpy(1.0 / norm(phi) - 1.0, phi);
    // Next right-hand side: the collocation residual of the direction.
    for (Eigen::Index k = 0; k < r.stage.size(); ++k) r.stage.data()[k] = 0;
    r.step = phi.x;
  }
  phi.axpy(direction - 1.0, phi);
  CyclePoint first = describe(U, phi, 0, 0.0);
  if (floquet(U, J, first)) {
    first.type = "EP";
    br.points.push_back(first);
  }
  start_along(U, phi, stages(U), U.K, br);
}

}  // namespace stsp::detail
