#include "stsp/model/stsp_network.hpp"

#include <utility>

#include <array>
#include <cmath>
#include <limits>
#include <fmt/format.h>
#include <vector>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"

namespace stsp {

namespace {

// The message is formatted only when the check fails: validate() runs at
// every step of a parameter ramp.
template <typename... Args>
void require(bool ok, fmt::format_string<Args...> what, Args&&... args) {
  if (!ok) throw InputError(fmt::format(what, std::forward<Args>(args)...));
}

void require_finite(const char* name, double v) {
  require(std::isfinite(v), "parameter {} = {} is not finite", name, v);
}

}  // namespace

void StspParameters::validate() const {
  require(n >= 2, "parameter n = {} must be at least 2 neurons", n);
  require(n <= limits::kMaxNeurons,
          "parameter n = {} neurons exceeds the limit of {} (the series and Lyapunov memory, see core/limits.hpp)",
          n, limits::kMaxNeurons);
  const std::pair<const char*, double> all[] = {{"gamma", gamma}, {"a", a},       {"w0", w0},
                                                {"z0", z0},       {"umax", umax}, {"tu", tu},
                                                {"tphi", tphi},   {"p", p},       {"r", r}};
  for (const auto& [name, v] : all) require_finite(name, v);
  require(gamma > 0, "parameter gamma = {} must be > 0 (1/s)", gamma);
  require(a > 0, "parameter a = {} must be > 0", a);
  require(w0 >= 0, "parameter w0 = {} must be >= 0", w0);
  require(z0 >= 0, "parameter z0 = {} must be >= 0", z0);
  require(umax >= 1, "parameter umax = {} must be >= 1", umax);
  require(tu > 0, "parameter tu = {} must be > 0 (s)", tu);
  require(tphi > 0, "parameter tphi = {} must be > 0 (s)", tphi);
  require(p > 0 && p <= 1, "parameter p = {} must lie in (0, 1]", p);
  require(r > 0, "parameter r = {} must be > 0 (m)", r);
}

std::vector<std::string> StspParameters::names() {
  return {"gamma", "a", "w0", "z0", "umax", "tu", "tphi", "p", "r"};
}

double StspParameters::get(const std::string& name) const {
  if (name == "gamma") return gamma;
  if (name == "a") return a;
  if (name == "w0") return w0;
  if (name == "z0") return z0;
  if (name == "umax") return umax;
  if (name == "tu") return tu;
  if (name == "tphi") return tphi;
  if (name == "p") return p;
  if (name == "r") return r;
  throw InputError(fmt::format("unknown STSP parameter '{}' (known: {})", name,
                               fmt::join(names(), ", ")));
}

void StspParameters::set(const std::string& name, double value) {
  StspParameters q = *this;
  if (name == "gamma") q.gamma = value;
  else if (name == "a") q.a = value;
  else if (name == "w0") q.w0 = value;
  else if (name == "z0") q.z0 = value;
  else if (name == "umax") q.umax = value;
  else if (name == "tu") q.tu = value;
  else if (name == "tphi") q.tphi = value;
  else if (name == "p") q.p = value;
  else if (name == "r") q.r = value;
  else (void)get(name);  // throws the unknown-name error
  q.validate();
  *this = q;
}

double firing_rate(double a, double x) {
  const double s = a * x;
  if (s >= 0) return 1.0 / (1.0 + std::exp(-s));
  const double e = std::exp(s);
  return e / (1.0 + e);
}

StspNetworkCore::StspNetworkCore(const StspParameters& p) : p_(p) { p_.validate(); }

void StspNetworkCore::targets(ConstVecRef state, VecRef xt) const {
  const double pr = p_.p * p_.r;
  for (int i = 0; i < p_.n; ++i) xt[i] = pr * (2.0 * firing_rate(p_.a, state[i]) - 1.0);
}

namespace {

// Right-hand side of the whole network given each neuron's excitatory drive.
// Inhibition is computed as (total - own) so the cost stays O(N). NN > 0
// fixes N at compile time (the robot's N = 3, on arrays, see open_rk4_step),
// NN = 0 takes p.n; the calls on Eigen vectors stay general in N: unrolled
// for N = 3 there, as the linearisation is, it ran slower. `rates`, when
// given, receives the firing rates y_j of s.
template <int NN = 0, class S, class F, class Drive>
void network_rhs(const StspParameters& p, const S& s, F& f, Drive drive,
                 double* rates = nullptr) {
  const int n = NN > 0 ? NN : p.n;
  // Parameters in locals: f might alias p for all the compiler knows, which
  // would make it reload them after every store.
  const double a = p.a, gamma = p.gamma, z0 = p.z0, umax = p.umax, tu = p.tu, tphi = p.tphi;
  const bool stat = p.static_synapses;
  // The exp() calls first and alone: every register is the callee's to
  // clobber, so the fewer values live across them, the fewer spills.
  for (int j = 0; j < n; ++j) f[n + j] = firing_rate(a, s[j]);  // scratch: y_j
  if (rates)
    for (int j = 0; j < n; ++j) rates[j] = f[n + j];
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const double eff = stat ? 1.0 : s[n + j] * s[2 * n + j];
    f[j] = eff * f[n + j];  // scratch: presynaptic output, overwritten below
    total += f[j];
  }
  for (int j = 0; j < n; ++j) {
    const double y = f[n + j];
    const double u = s[n + j], phi = s[2 * n + j];
    const double own = f[j];
    f[j] = -gamma * s[j] + drive(j, y) - z0 * (total - own);
    f[n + j] = (1.0 + (umax - 1.0) * y - u) / tu;
    f[2 * n + j] = (1.0 - u * y / umax - phi) / tphi;
  }
}

// d f / d state; `self_slope(j, dy)` is the derivative of neuron j's own
// excitatory drive with respect to x_j.
template <class SelfSlope>
void network_jacobian(const StspParameters& p, ConstVecRef s, MatRef J, SelfSlope self_slope) {
  const int n = p.n;
  J.setZero();
  for (int j = 0; j < n; ++j) {
    const double y = firing_rate(p.a, s[j]);
    const double dy = p.a * y * (1.0 - y);
    const double u = s[n + j], phi = s[2 * n + j];
    const double eff = p.static_synapses ? 1.0 : u * phi;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      J(i, j) = -p.z0 * eff * dy;
      if (!p.static_synapses) {
        J(i, n + j) = -p.z0 * phi * y;
        J(i, 2 * n + j) = -p.z0 * u * y;
      }
    }
    J(j, j) = -p.gamma + self_slope(j, dy);
    J(n + j, j) = (p.umax - 1.0) * dy / p.tu;
    J(n + j, n + j) = -1.0 / p.tu;
    J(2 * n + j, j) = -u * dy / (p.umax * p.tphi);
    J(2 * n + j, n + j) = -y / (p.umax * p.tphi);
    J(2 * n + j, 2 * n + j) = -1.0 / p.tphi;
  }
}

}  // namespace

IsolatedNetwork::IsolatedNetwork(const StspParameters& p) : StspNetworkCore(p) {}

std::vector<std::string> IsolatedNetwork::state_names() const {
  std::vector<std::string> names;
  for (const char* v : {"x", "u", "phi"})
    for (int i = 0; i < p_.n; ++i) names.push_back(fmt::format("{}{}", v, i + 1));
  return names;
}

Vec IsolatedNetwork::default_initial_state() const {
  // Neurons at rest, synapses at unequal recovery levels, as a network that has
  // just been active would leave them. Unequal values matter: equal ones keep a
  // trajectory on an invariant subspace of the permutation symmetry forever.
  // (At C1 the isolated network is bistable; starts with equal vesicle levels
  // and unequal potentials tend to the one-winner oscillation instead.)
  Vec x(dim());
  for (int i = 0; i < p_.n; ++i) {
    x[i] = 0.0;
    x[p_.n + i] = 1.0;
    x[2 * p_.n + i] = 0.2 + 0.7 * i / (p_.n - 1);
  }
  return x;
}

void IsolatedNetwork::rhs(double, ConstVecRef x, VecRef f) const {
  const double w0 = p_.w0;
  auto drive = [w0](int, double y) { return w0 * y; };
  if (p_.n != 3) {
    network_rhs(p_, x, f, drive);
    return;
  }
  // On local arrays, as OpenNetwork::rhs: the same arithmetic, with no
  // aliasing between x, f and the parameters for the compiler to allow for.
  std::array<double, 9> s, out;
  for (int i = 0; i < 9; ++i) s[i] = x[i];
  network_rhs<3>(p_, s, out, drive);
  for (int i = 0; i < 9; ++i) f[i] = out[i];
}

void IsolatedNetwork::jacobian(double, ConstVecRef x, MatRef J) const {
  const double w0 = p_.w0;
  network_jacobian(p_, x, J, [w0](int, double dy) { return w0 * dy; });
}

namespace {

// Per-neuron coefficients of the network's Jacobian, one row per neuron:
// along a tangent vector v, neuron j's inhibitory output changes by
// a_j vx_j + b_j vu_j + c_j vphi_j, and
//   (J v)_x_i   = d_i vx_i - z0 (sum_j out_j - out_i)
//   (J v)_u_i   = e_i vx_i - vu_i / tu
//   (J v)_phi_i = g_i vx_i + h_i vu_i - vphi_i / tphi.
struct TangentCoefficients {
  double *a, *b, *c, *d, *e, *g, *h;
};
struct ConstTangentCoefficients {
  const double *a, *b, *c, *d, *e, *g, *h;
  ConstTangentCoefficients(const double* a_, const double* b_, const double* c_,
                           const double* d_, const double* e_, const double* g_,
                           const double* h_)
      : a(a_), b(b_), c(c_), d(d_), e(e_), g(g_), h(h_) {}
  // Implicit: a read-only view of the same arrays.
  ConstTangentCoefficients(const TangentCoefficients& k)  // NOLINT(google-explicit-constructor)
      : ConstTangentCoefficients(k.a, k.b, k.c, k.d, k.e, k.g, k.h) {}
};

// NN > 0 fixes the network size at compile time (the common N = 3), so the
// loops unroll; __restrict tells the compiler the output column cannot
// overwrite the coefficients it keeps in registers.
template <int NN>
void tangent_columns(int n_dyn, const ConstTangentCoefficients& k, double* own_scratch,
                     double z0, double inv_tu, double inv_tphi, const Eigen::Ref<const Mat>& S,
                     MatRef dS) {
  const int n = NN > 0 ? NN : n_dyn;
  const double* __restrict a = k.a;
  const double* __restrict b = k.b;
  const double* __restrict c = k.c;
  const double* __restrict d = k.d;
  const double* __restrict e = k.e;
  const double* __restrict g = k.g;
  const double* __restrict h = k.h;
  // For a fixed N the scratch is local, so it can live in registers.
  std::array<double, (NN > 0 ? NN : 1)> own_local;
  double* __restrict own = NN > 0 ? own_local.data() : own_scratch;
  for (Eigen::Index col = 0; col < S.cols(); ++col) {
    const double* __restrict v = S.col(col).data();
    double* __restrict w = dS.col(col).data();
    double total = 0.0;
    for (int j = 0; j < n; ++j) {
      own[j] = a[j] * v[j] + b[j] * v[n + j] + c[j] * v[2 * n + j];
      total += own[j];
    }
    for (int j = 0; j < n; ++j) {
      w[j] = d[j] * v[j] - z0 * (total - own[j]);
      w[n + j] = e[j] * v[j] - inv_tu * v[n + j];
      w[2 * n + j] = g[j] * v[j] + h[j] * v[n + j] - inv_tphi * v[2 * n + j];
    }
  }
}

}  // namespace

namespace {

struct LinearisationSums {
  double total;  // sum_j out_j, the inhibition before the own term is removed
  double trace;  // tr J
};

// Firing rates y_j, inhibitory outputs out_j = eff_j y_j and the Jacobian's
// coefficients at x: the one place the network is linearised.
template <int NN>
LinearisationSums linearise_network_n(const StspParameters& p, ConstVecRef x, double* y,
                                      double* out, const TangentCoefficients& k) {
  const int n = NN > 0 ? NN : p.n;
  const double gamma = p.gamma, w0 = p.w0, umax = p.umax, tu = p.tu, tphi = p.tphi;
  const bool stat = p.static_synapses;
  double total = 0.0, trace = -n * (1.0 / tu + 1.0 / tphi);
  // Divisions out of the loop: this runs at every stage of a tangent flow.
  const double e_scale = (umax - 1.0) / tu, inv_umax_tphi = 1.0 / (umax * tphi);
  for (int j = 0; j < n; ++j) {
    const double u = x[n + j], phi = x[2 * n + j];
    y[j] = firing_rate(p.a, x[j]);
    const double dy = p.a * y[j] * (1.0 - y[j]);
    const double eff = stat ? 1.0 : u * phi;
    out[j] = eff * y[j];
    total += out[j];
    k.a[j] = eff * dy;
    k.b[j] = stat ? 0.0 : y[j] * phi;
    k.c[j] = stat ? 0.0 : y[j] * u;
    k.d[j] = -gamma + w0 * dy;
    trace += k.d[j];
    k.e[j] = e_scale * dy;
    k.g[j] = -u * dy * inv_umax_tphi;
    k.h[j] = -y[j] * inv_umax_tphi;
  }
  return {total, trace};
}

LinearisationSums linearise_network(const StspParameters& p, ConstVecRef x, double* y,
                                    double* out, const TangentCoefficients& k) {
  return p.n == 3 ? linearise_network_n<3>(p, x, y, out, k)
                  : linearise_network_n<0>(p, x, y, out, k);
}

}  // namespace

namespace {

// The network's variational right-hand side, with NN as in network_rhs_n.
template <int NN>
double network_rhs_tangent(const StspParameters& p, ConstVecRef x, const Eigen::Ref<const Mat>& S,
                           VecRef f, MatRef dS) {
  const int n = NN > 0 ? NN : p.n;
  // Coefficients in a stack buffer for networks of up to 32 neurons, so the
  // inner loop of every variational integration allocates nothing.
  constexpr int kStack = 32, kArrays = 10;
  double stack[kArrays * kStack];
  std::vector<double> heap;
  double* buf = stack;
  if (n > kStack) {
    heap.resize(kArrays * static_cast<std::size_t>(n));
    buf = heap.data();
  }
  double* y = buf;
  double* out = buf + n;  // eff_j y_j, neuron j's inhibitory output
  const TangentCoefficients k{buf + 2 * n, buf + 3 * n, buf + 4 * n, buf + 5 * n,
                              buf + 6 * n, buf + 7 * n, buf + 8 * n};
  double* own = buf + 9 * n;
  const auto [total, trace] = linearise_network_n<NN>(p, x, y, out, k);
  const double gamma = p.gamma, w0 = p.w0, z0 = p.z0, umax = p.umax, tu = p.tu,
               tphi = p.tphi;
  for (int j = 0; j < n; ++j) {
    const double u = x[n + j], phi = x[2 * n + j];
    // The same expressions as network_rhs, so f is bit-identical to rhs().
    f[j] = -gamma * x[j] + w0 * y[j] - z0 * (total - out[j]);
    f[n + j] = (1.0 + (umax - 1.0) * y[j] - u) / tu;
    f[2 * n + j] = (1.0 - u * y[j] / umax - phi) / tphi;
  }
  tangent_columns<NN>(n, k, own, z0, 1.0 / tu, 1.0 / tphi, S, dS);
  return trace;
}

}  // namespace

double IsolatedNetwork::rhs_tangent(double, ConstVecRef x, const Eigen::Ref<const Mat>& S,
                                    VecRef f, MatRef dS) const {
  return p_.n == 3 ? network_rhs_tangent<3>(p_, x, S, f, dS)
                   : network_rhs_tangent<0>(p_, x, S, f, dS);
}

namespace {

// In the neuron's own coordinates (x_i, u_i, phi_i) the Jacobian is
//   B_i = [[d_i + z0 a_i, z0 b_i, z0 c_i], [e_i, -1/tu, 0], [g_i, h_i, -1/tphi]]
// plus -z0 e_x w^T with w = (a, b, c) and e_x the indicator of the x rows.
// So I - gamma J = M + gamma z0 e_x w^T with M = blockdiag(I - gamma B_i),
// and Sherman-Morrison gives
//   (I - gamma J)^{-1} r = M^{-1} r - M^{-1} e_x (gamma z0 w^T M^{-1} r) / s,
//   s = 1 + gamma z0 w^T M^{-1} e_x.
// Each block is solved by elimination from its u and phi rows (whose pivots
// 1 + gamma/tu and 1 + gamma/tphi are >= 1 for gamma >= 0) into its x row.
class NetworkJacobian final : public StructuredJacobian {
 public:
  explicit NetworkJacobian(const StspParameters& p)
      : p_(p), n_(p.n), coef_(static_cast<std::size_t>(kArrays) * p.n),
        own_(static_cast<std::size_t>(p.n)) {}

  void linearise(double, ConstVecRef x) override {
    linearise_network(p_, x, at(0), at(1), {at(2), at(3), at(4), at(5), at(6), at(7), at(8)});
    factored_ = false;
  }

  void apply(ConstVecRef v, VecRef Jv) const override {
    const ConstTangentCoefficients k(at(2), at(3), at(4), at(5), at(6), at(7), at(8));
    tangent_columns<0>(n_, k, own_.data(), p_.z0, 1.0 / p_.tu, 1.0 / p_.tphi,
                       Eigen::Map<const Mat>(v.data(), v.size(), 1),
                       Eigen::Map<Mat>(Jv.data(), Jv.size(), 1));
  }

  bool solve_shifted(double gamma, ConstVecRef r, VecRef z) override {
    if (!factored_ || gamma != gamma_) {
      if (!factor(gamma)) return false;
    }
    const int n = n_;
    const double *a = at(2), *b = at(3), *c = at(4);
    const double *inv_p = at(9), *beta1 = at(10), *beta2 = at(11), *m01 = at(12),
                 *m02 = at(13), *m21 = at(14);
    const double inv_m11 = 1.0 / (1.0 + gamma / p_.tu), inv_m22 = 1.0 / (1.0 + gamma / p_.tphi);
    double wr = 0.0;  // w^T M^{-1} r
    for (int i = 0; i < n; ++i) {
      const double alpha1 = r[n + i] * inv_m11;
      const double alpha2 = (r[2 * n + i] - m21[i] * alpha1) * inv_m22;
      const double zx = (r[i] - m01[i] * alpha1 - m02[i] * alpha2) * inv_p[i];
      z[i] = zx;
      z[n + i] = alpha1 + beta1[i] * zx;
      z[2 * n + i] = alpha2 + beta2[i] * zx;
      wr += a[i] * z[i] + b[i] * z[n + i] + c[i] * z[2 * n + i];
    }
    // M^{-1} e_x has the components (1, beta1_i, beta2_i) / p_i.
    const double scale = gamma * p_.z0 * wr / s_;
    for (int i = 0; i < n; ++i) {
      const double q = scale * inv_p[i];
      z[i] -= q;
      z[n + i] -= q * beta1[i];
      z[2 * n + i] -= q * beta2[i];
    }
    return true;
  }

 private:
  // y, out, a, b, c, d, e, g, h, then the factorisation: 1/p, beta1, beta2,
  // m01, m02, m21.
  static constexpr int kArrays = 15;
  double* at(int k) { return coef_.data() + static_cast<std::size_t>(k) * n_; }
  const double* at(int k) const { return coef_.data() + static_cast<std::size_t>(k) * n_; }

  bool factor(double gamma) {
    const int n = n_;
    const double z0 = p_.z0;
    const double *a = at(2), *b = at(3), *c = at(4), *d = at(5), *e = at(6), *g = at(7),
                 *h = at(8);
    double *inv_p = at(9), *beta1 = at(10), *beta2 = at(11), *m01 = at(12), *m02 = at(13),
           *m21 = at(14);
    const double m11 = 1.0 + gamma / p_.tu, m22 = 1.0 + gamma / p_.tphi;
    constexpr double tiny = 64 * std::numeric_limits<double>::epsilon();
    double wm = 0.0, wm_abs = 0.0;  // w^T M^{-1} e_x and the sum of its terms' moduli
    for (int i = 0; i < n; ++i) {
      const double m00 = 1.0 - gamma * (d[i] + z0 * a[i]);
      m01[i] = -gamma * z0 * b[i];
      m02[i] = -gamma * z0 * c[i];
      m21[i] = -gamma * h[i];
      beta1[i] = gamma * e[i] / m11;
      beta2[i] = (gamma * g[i] - m21[i] * beta1[i]) / m22;
      const double t1 = m01[i] * beta1[i], t2 = m02[i] * beta2[i];
      const double pivot = m00 + t1 + t2;
      if (!(std::abs(pivot) > tiny * (std::abs(m00) + std::abs(t1) + std::abs(t2))))
        return false;
      inv_p[i] = 1.0 / pivot;
      const double term = (a[i] + b[i] * beta1[i] + c[i] * beta2[i]) * inv_p[i];
      wm += term;
      wm_abs += std::abs(term);
    }
    s_ = 1.0 + gamma * z0 * wm;
    if (!(std::abs(s_) > tiny * (1.0 + gamma * z0 * wm_abs)) || !std::isfinite(s_)) return false;
    gamma_ = gamma;
    factored_ = true;
    return true;
  }

  StspParameters p_;
  int n_;
  std::vector<double> coef_;
  mutable std::vector<double> own_;  // scratch of apply()
  double gamma_ = 0.0, s_ = 1.0;
  bool factored_ = false;
};

}  // namespace

std::unique_ptr<StructuredJacobian> IsolatedNetwork::structured_jacobian() const {
  return std::make_unique<NetworkJacobian>(p_);
}

std::vector<std::string> IsolatedNetwork::parameter_names() const {
  return StspParameters::names();
}

double IsolatedNetwork::parameter(const std::string& name) const { return p_.get(name); }

void IsolatedNetwork::set_parameter(const std::string& name, double value) {
  p_.set(name, value);
}

void IsolatedNetwork::parameter_derivative(const std::string& name, double, ConstVecRef x,
                                           VecRef d) const {
  const int n = p_.n;
  d.setZero();
  (void)p_.get(name);  // rejects unknown names
  auto eff = [&](int j) { return p_.static_synapses ? 1.0 : x[n + j] * x[2 * n + j]; };
  double total = 0.0;  // Σ_j eff_j y_j, or its a-derivative for name == "a"
  for (int j = 0; j < n; ++j) {
    const double y = firing_rate(p_.a, x[j]);
    total += eff(j) * (name == "a" ? x[j] * y * (1.0 - y) : y);
  }
  for (int j = 0; j < n; ++j) {
    const double y = firing_rate(p_.a, x[j]);
    const double u = x[n + j], phi = x[2 * n + j];
    if (name == "gamma") {
      d[j] = -x[j];
    } else if (name == "a") {
      const double dya = x[j] * y * (1.0 - y);
      d[j] = p_.w0 * dya - p_.z0 * (total - eff(j) * dya);
      d[n + j] = (p_.umax - 1.0) * dya / p_.tu;
      d[2 * n + j] = -u * dya / (p_.umax * p_.tphi);
    } else if (name == "w0") {
      d[j] = y;
    } else if (name == "z0") {
      d[j] = -(total - eff(j) * y);
    } else if (name == "umax") {
      d[n + j] = y / p_.tu;
      d[2 * n + j] = u * y / (p_.umax * p_.umax * p_.tphi);
    } else if (name == "tu") {
      d[n + j] = -(1.0 + (p_.umax - 1.0) * y - u) / (p_.tu * p_.tu);
    } else if (name == "tphi") {
      d[2 * n + j] = -(1.0 - u * y / p_.umax - phi) / (p_.tphi * p_.tphi);
    }
    // p and r drop out of the isolated network: derivative zero.
  }
}

double IsolatedNetwork::divergence(double, ConstVecRef x) const {
  double tr = -p_.n * (p_.gamma + 1.0 / p_.tu + 1.0 / p_.tphi);
  for (int j = 0; j < p_.n; ++j) {
    const double y = firing_rate(p_.a, x[j]);
    tr += p_.w0 * p_.a * y * (1.0 - y);
  }
  return tr;
}

std::vector<std::string> IsolatedNetwork::observable_names() const {
  std::vector<std::string> names;
  for (const char* v : {"y", "xt"})
    for (int i = 0; i < p_.n; ++i) names.push_back(fmt::format("{}{}", v, i + 1));
  return names;
}

void IsolatedNetwork::observables(ConstVecRef x, VecRef out) const {
  const double pr = p_.p * p_.r;
  for (int i = 0; i < p_.n; ++i) {
    const double y = firing_rate(p_.a, x[i]);
    out[i] = y;
    out[p_.n + i] = pr * (2.0 * y - 1.0);
  }
}

std::unique_ptr<Model> IsolatedNetwork::clone() const {
  return std::make_unique<IsolatedNetwork>(*this);
}

OpenNetwork::OpenNetwork(const StspParameters& p) : StspNetworkCore(p) {}

Vec OpenNetwork::default_initial_state() const { return IsolatedNetwork(p_).default_initial_state(); }

void OpenNetwork::rhs(ConstVecRef state, ConstVecRef xa, VecRef f) const {
  const double g = input_gain(), pr = p_.p * p_.r;
  network_rhs(p_, state, f, [&](int j, double) { return g * (xa[j] + pr); });
}

void OpenNetwork::rhs(ConstVecRef state, ConstVecRef xa, VecRef f, VecRef rates) const {
  const double g = input_gain(), pr = p_.p * p_.r;
  auto drive = [&](int j, double) { return g * (xa[j] + pr); };
  if (p_.n != 3) {
    network_rhs(p_, state, f, drive, rates.data());
    return;
  }
  // The robot's network, once per physics step: on local arrays, which
  // nothing else can alias (cf. open_rk4_step).
  std::array<double, 9> s, out;
  std::array<double, 3> y;
  for (int i = 0; i < 9; ++i) s[i] = state[i];
  network_rhs<3>(p_, s, out, drive, y.data());
  for (int i = 0; i < 9; ++i) f[i] = out[i];
  for (int i = 0; i < 3; ++i) rates[i] = y[i];
}

namespace {

// Work space of open_rk4_step: arrays on the stack for a fixed N, vectors
// otherwise (left uninitialised: every element is written before it is read).
template <int NN>
struct StepBuffer {
  using type = std::array<double, 3 * NN>;
  static type make(int) {
    type b;
    return b;
  }
};
template <>
struct StepBuffer<0> {
  using type = Vec;
  static type make(int size) { return Vec(size); }
};

// The classical RK4 step with the input held, element by element in the
// order of the Eigen expressions it replaced in the robot's world
//   tmp = s + 0.5 h k1, k2 = f(tmp), ..., s += (h / 6) (k1 + 2 k2 + 2 k3 + k4),
// so that the state comes out bit for bit the same. The drives
// g (x^a_j + pR) are the same in every stage and computed once. The stages
// run in a loop so that network_rhs has one call site here and is inlined
// on the local arrays (no aliasing to rule out at run time).
template <int NN>
void open_rk4_step(const StspParameters& p, double g, VecRef state, ConstVecRef xa,
                   ConstVecRef k1, double h) {
  const int n = NN > 0 ? NN : p.n, dim = 3 * n;
  using Buffer = StepBuffer<NN>;
  auto s = Buffer::make(dim), tmp = Buffer::make(dim), drive = Buffer::make(dim);
  std::array<typename Buffer::type, 4> k{Buffer::make(dim), Buffer::make(dim), Buffer::make(dim),
                                         Buffer::make(dim)};
  const double pr = p.p * p.r;
  for (int j = 0; j < n; ++j) drive[j] = g * (xa[j] + pr);
  auto held = [&drive](int j, double) { return drive[j]; };
  for (int i = 0; i < dim; ++i) {
    s[i] = state[i];
    k[0][i] = k1[i];
  }
  const double half = 0.5 * h, step[3] = {half, half, h};
  for (int stage = 1; stage < 4; ++stage) {
    const auto& prev = k[static_cast<std::size_t>(stage - 1)];
    for (int i = 0; i < dim; ++i) tmp[i] = s[i] + step[stage - 1] * prev[i];
    network_rhs<NN>(p, tmp, k[static_cast<std::size_t>(stage)], held);
  }
  const double sixth = h / 6.0;
  for (int i = 0; i < dim; ++i)
    state[i] = s[i] + sixth * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
}

}  // namespace

void OpenNetwork::rk4_step(VecRef state, ConstVecRef xa, ConstVecRef k1, double h) const {
  if (p_.n == 3) open_rk4_step<3>(p_, input_gain(), state, xa, k1, h);
  else open_rk4_step<0>(p_, input_gain(), state, xa, k1, h);
}

void OpenNetwork::jacobian(ConstVecRef state, MatRef J) const {
  network_jacobian(p_, state, J, [](int, double) { return 0.0; });
}

}  // namespace stsp
