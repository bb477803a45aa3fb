#include "stsp/stsp_network.hpp"

#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "stsp/error.hpp"

namespace stsp {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

void require_finite(const char* name, double v) {
  require(std::isfinite(v), fmt::format("parameter {} = {} is not finite", name, v));
}

}  // namespace

void StspParameters::validate() const {
  require(n >= 2, fmt::format("parameter n = {} must be at least 2 neurons", n));
  const std::pair<const char*, double> all[] = {{"gamma", gamma}, {"a", a},       {"w0", w0},
                                                {"z0", z0},       {"umax", umax}, {"tu", tu},
                                                {"tphi", tphi},   {"p", p},       {"r", r}};
  for (const auto& [name, v] : all) require_finite(name, v);
  require(gamma > 0, fmt::format("parameter gamma = {} must be > 0 (1/s)", gamma));
  require(a > 0, fmt::format("parameter a = {} must be > 0", a));
  require(w0 >= 0, fmt::format("parameter w0 = {} must be >= 0", w0));
  require(z0 >= 0, fmt::format("parameter z0 = {} must be >= 0", z0));
  require(umax >= 1, fmt::format("parameter umax = {} must be >= 1", umax));
  require(tu > 0, fmt::format("parameter tu = {} must be > 0 (s)", tu));
  require(tphi > 0, fmt::format("parameter tphi = {} must be > 0 (s)", tphi));
  require(p > 0 && p <= 1, fmt::format("parameter p = {} must lie in (0, 1]", p));
  require(r > 0, fmt::format("parameter r = {} must be > 0 (m)", r));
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
// Inhibition is computed as (total - own) so the cost stays O(N).
template <class Drive>
void network_rhs(const StspParameters& p, ConstVecRef s, VecRef f, Drive drive) {
  const int n = p.n;
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const double y = firing_rate(p.a, s[j]);
    const double eff = p.static_synapses ? 1.0 : s[n + j] * s[2 * n + j];
    f[j] = eff * y;  // scratch: presynaptic output, overwritten below
    f[n + j] = y;    // scratch: firing rate, so exp() runs once per neuron
    total += f[j];
  }
  for (int j = 0; j < n; ++j) {
    const double y = f[n + j];
    const double u = s[n + j], phi = s[2 * n + j];
    const double own = f[j];
    f[j] = -p.gamma * s[j] + drive(j, y) - p.z0 * (total - own);
    f[n + j] = (1.0 + (p.umax - 1.0) * y - u) / p.tu;
    f[2 * n + j] = (1.0 - u * y / p.umax - phi) / p.tphi;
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
  network_rhs(p_, x, f, [w0](int, double y) { return w0 * y; });
}

void IsolatedNetwork::jacobian(double, ConstVecRef x, MatRef J) const {
  const double w0 = p_.w0;
  network_jacobian(p_, x, J, [w0](int, double dy) { return w0 * dy; });
}

void IsolatedNetwork::rhs_tangent(double, ConstVecRef x, const Eigen::Ref<const Mat>& S,
                                  VecRef f, MatRef dS) const {
  const int n = p_.n;
  // Per-neuron coefficients of J; a stack buffer for networks of up to 32
  // neurons keeps the inner loop of every variational integration free of
  // allocations.
  constexpr int kStack = 32;
  double stack[4 * kStack];
  std::vector<double> heap;
  double* c = stack;
  if (n > kStack) {
    heap.resize(4 * static_cast<std::size_t>(n));
    c = heap.data();
  }
  double* y = c;             // firing rate y_j
  double* dy = c + n;        // dy_j / dx_j
  double* eff = c + 2 * n;   // synaptic efficacy u_j phi_j (1 when static)
  double* out = c + 3 * n;   // eff_j y_j, neuron j's inhibitory output
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    y[j] = firing_rate(p_.a, x[j]);
    dy[j] = p_.a * y[j] * (1.0 - y[j]);
    eff[j] = p_.static_synapses ? 1.0 : x[n + j] * x[2 * n + j];
    out[j] = eff[j] * y[j];
    total += out[j];
  }
  const double inv_tu = 1.0 / p_.tu, inv_tphi = 1.0 / p_.tphi, inv_umax = 1.0 / p_.umax;
  for (int j = 0; j < n; ++j) {
    const double u = x[n + j], phi = x[2 * n + j];
    f[j] = -p_.gamma * x[j] + p_.w0 * y[j] - p_.z0 * (total - out[j]);
    // The same expressions as network_rhs, so f is bit-identical to rhs().
    f[n + j] = (1.0 + (p_.umax - 1.0) * y[j] - u) / p_.tu;
    f[2 * n + j] = (1.0 - u * y[j] / p_.umax - phi) / p_.tphi;
  }
  for (Eigen::Index k = 0; k < S.cols(); ++k) {
    const double* v = S.col(k).data();
    double* w = dS.col(k).data();
    // w = d(inhibitory output)_j along v, summed over j once; each neuron
    // receives the sum minus its own share.
    double dtotal = 0.0;
    for (int j = 0; j < n; ++j) {
      double d = eff[j] * dy[j] * v[j];
      if (!p_.static_synapses) d += y[j] * (x[2 * n + j] * v[n + j] + x[n + j] * v[2 * n + j]);
      w[j] = d;  // scratch, overwritten below
      dtotal += d;
    }
    for (int j = 0; j < n; ++j) {
      const double vx = v[j], vu = v[n + j], vphi = v[2 * n + j];
      w[j] = (-p_.gamma + p_.w0 * dy[j]) * vx - p_.z0 * (dtotal - w[j]);
      w[n + j] = ((p_.umax - 1.0) * dy[j] * vx - vu) * inv_tu;
      w[2 * n + j] = (-(x[n + j] * dy[j] * vx + y[j] * vu) * inv_umax - vphi) * inv_tphi;
    }
  }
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

void OpenNetwork::jacobian(ConstVecRef state, MatRef J) const {
  network_jacobian(p_, state, J, [](int, double) { return 0.0; });
}

}  // namespace stsp
