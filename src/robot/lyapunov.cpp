#include "stsp/robot/lyapunov.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "stsp/core/error.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::robot {

namespace {

using Q = std::array<double, 4>;  // w, x, y, z
using V = std::array<double, 3>;

Q mul(const Q& a, const Q& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Q conj(const Q& q) { return {q[0], -q[1], -q[2], -q[3]}; }

Q normalised(const Q& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

V rotate(const Q& q, const V& v) {
  const Q p = mul(mul(q, {0.0, v[0], v[1], v[2]}), conj(q));
  return {p[1], p[2], p[3]};
}

// Rotation vector (axis times angle, |angle| <= π) of a unit quaternion.
V rotation_vector(Q q) {
  q = normalised(q);
  if (q[0] < 0) q = {-q[0], -q[1], -q[2], -q[3]};
  const double s = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double f = s > 1e-300 ? 2.0 * std::atan2(s, q[0]) / s : 2.0;
  return {f * q[1], f * q[2], f * q[3]};
}

Q exp_rotation(const V& r) {
  const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (angle < 1e-300) return {1.0, 0.5 * r[0], 0.5 * r[1], 0.5 * r[2]};
  const double s = std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), s * r[0], s * r[1], s * r[2]};
}

double sq(const V& a, const V& b, double scale) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s / (scale * scale);
}

double body_distance2(const BodySnapshot& a, const BodySnapshot& b, double radius) {
  const V turn = rotation_vector(mul(normalised(b.quaternion), conj(normalised(a.quaternion))));
  return sq(a.position, b.position, radius) + turn[0] * turn[0] + turn[1] * turn[1] +
         turn[2] * turn[2] + sq(a.velocity, b.velocity, radius) +
         sq(a.angular_velocity, b.angular_velocity, 1.0);
}

// Moves b by the rigid motion (turn g about pivot, then shift).
void move_body(BodySnapshot& b, const Q& g, const V& pivot, const V& shift) {
  const V rel{b.position[0] - pivot[0], b.position[1] - pivot[1], b.position[2] - pivot[2]};
  const V r = rotate(g, rel);
  for (int i = 0; i < 3; ++i) b.position[i] = pivot[i] + r[i] + shift[i];
  b.quaternion = mul(g, b.quaternion);
  b.velocity = rotate(g, b.velocity);
  b.angular_velocity = rotate(g, b.angular_velocity);
}

// b moved onto a by the symmetry of the environment.
WorldSnapshot aligned(const WorldSnapshot& a, WorldSnapshot b, SymmetryReduction reduction) {
  if (reduction == SymmetryReduction::None) return b;
  const auto& sa = a.robots.front().shell;
  const auto& sb = b.robots.front().shell;
  V shift{sa.position[0] - sb.position[0], sa.position[1] - sb.position[1],
          sa.position[2] - sb.position[2]};
  // The twist about the vertical of the relative orientation.
  const Q d = mul(normalised(sa.quaternion), conj(normalised(sb.quaternion)));
  const double n = std::hypot(d[0], d[3]);
  const Q g = n > 1e-12 ? Q{d[0] / n, 0.0, 0.0, d[3] / n} : Q{1.0, 0.0, 0.0, 0.0};
  if (reduction == SymmetryReduction::GroundPlane) shift[2] = 0.0;
  const V pivot = sb.position;
  for (auto& r : b.robots) {
    move_body(r.shell, g, pivot, shift);
    for (auto& w : r.weights) move_body(w, g, pivot, shift);
  }
  return b;
}

double lerp(double a, double b, double s) { return a + s * (b - a); }

template <std::size_t N>
std::array<double, N> lerp(const std::array<double, N>& a, const std::array<double, N>& b,
                           double s) {
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = lerp(a[i], b[i], s);
  return out;
}

BodySnapshot lerp_body(const BodySnapshot& a, const BodySnapshot& b, double s) {
  BodySnapshot out;
  out.position = lerp(a.position, b.position, s);
  out.velocity = lerp(a.velocity, b.velocity, s);
  out.angular_velocity = lerp(a.angular_velocity, b.angular_velocity, s);
  const Q qa = normalised(a.quaternion);
  const V r = rotation_vector(mul(normalised(b.quaternion), conj(qa)));
  out.quaternion = mul(exp_rotation({s * r[0], s * r[1], s * r[2]}), qa);
  return out;
}

// The copy's state placed at fraction s of the way from a to b (b aligned).
WorldSnapshot between(const WorldSnapshot& a, const WorldSnapshot& b, double s) {
  WorldSnapshot out = b;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const auto& ra = a.robots[i];
    const auto& rb = b.robots[i];
    auto& r = out.robots[i];
    r.network = ra.network + s * (rb.network - ra.network);
    r.shell = lerp_body(ra.shell, rb.shell, s);
    for (std::size_t j = 0; j < 3; ++j) r.weights[j] = lerp_body(ra.weights[j], rb.weights[j], s);
    r.slider_position = lerp(ra.slider_position, rb.slider_position, s);
    r.slider_rate = lerp(ra.slider_rate, rb.slider_rate, s);
    r.servo_integral = lerp(ra.servo_integral, rb.servo_integral, s);
    r.servo_last_error = lerp(ra.servo_last_error, rb.servo_last_error, s);
    // The path counter follows the shell from where it now is.
    r.last_xy = {r.shell.position[0], r.shell.position[1]};
  }
  for (std::size_t i = 0; i < a.blocks.size(); ++i)
    out.blocks[i].body = lerp_body(a.blocks[i].body, b.blocks[i].body, s);
  return out;
}

}  // namespace

SymmetryReduction symmetry_reduction(const WorldConfig& c) {
  if (c.robots.size() != 1 || !c.layout.walls.empty() || !c.layout.blocks.empty())
    return SymmetryReduction::None;
  if (c.layout.ground) return SymmetryReduction::GroundPlane;
  return c.gravity == 0.0 ? SymmetryReduction::Free : SymmetryReduction::None;
}

std::string reduction_name(SymmetryReduction r) {
  switch (r) {
    case SymmetryReduction::None: return "none";
    case SymmetryReduction::GroundPlane: return "plane+yaw";
    case SymmetryReduction::Free: return "translation+yaw";
  }
  return "none";
}

void ClosedLoopLyapunovOptions::validate() const {
  if (!(std::isfinite(d0) && d0 > 0 && d0 < 1e-2))
    throw InputError(fmt::format("Lyapunov separation d0 = {} must lie in (0, 0.01)", d0));
  if (!(std::isfinite(interval) && interval > 0))
    throw InputError(fmt::format("Lyapunov interval {} s must be > 0", interval));
  if (blocks < 2) throw InputError(fmt::format("Lyapunov blocks {} must be >= 2", blocks));
}

double snapshot_distance(const WorldConfig& c, const WorldSnapshot& a, const WorldSnapshot& b0,
                         SymmetryReduction reduction) {
  const WorldSnapshot b = aligned(a, b0, reduction);
  const double radius = c.body.radius;
  double d2 = 0;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const auto& ra = a.robots[i];
    const auto& rb = b.robots[i];
    const double slope = c.robots[i].network.a;
    for (int j = 0; j < 9; ++j) {
      const double d = (rb.network[j] - ra.network[j]) * (j < 3 ? slope : 1.0);
      d2 += d * d;
    }
    d2 += body_distance2(ra.shell, rb.shell, radius);
    for (std::size_t j = 0; j < 3; ++j) d2 += body_distance2(ra.weights[j], rb.weights[j], radius);
    d2 += sq(ra.servo_last_error, rb.servo_last_error, radius) +
          sq(ra.servo_integral, rb.servo_integral, 1.0);
  }
  for (std::size_t i = 0; i < a.blocks.size(); ++i)
    d2 += body_distance2(a.blocks[i].body, b.blocks[i].body, radius);
  return std::sqrt(d2);
}

struct ClosedLoopLyapunov::Impl {
  ClosedLoopLyapunovOptions o;
  SymmetryReduction reduction;
  World copy;
  long every;
  std::vector<double> logs;  // ln(d / d0) of each counted interval

  Impl(const World& reference, const ClosedLoopLyapunovOptions& opts)
      : o(opts), reduction(symmetry_reduction(reference.config())), copy(reference.config()),
        every(0) {
    o.validate();
    every = steps_in(o.interval, reference.config().dt, "Lyapunov interval");
    WorldSnapshot s = reference.snapshot();
    // The first displacement lies in the first robot's membrane potentials;
    // the iteration turns it into the most unstable direction.
    const double slope = reference.config().robots.front().network.a;
    const double e = o.d0 / (slope * std::sqrt(3.0));
    s.robots.front().network[0] += e;
    s.robots.front().network[1] -= e;
    s.robots.front().network[2] += e;
    copy.restore(s);
  }

  void after_step(const World& ref) {
    for (int i = 0; i < ref.robot_count(); ++i)
      if (!(copy.network_parameters(i) == ref.network_parameters(i)))
        copy.set_network_parameters(i, ref.network_parameters(i));
    try {
      copy.step();
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("the Lyapunov copy failed: {}", e.what()));
    }
    if (copy.steps() != ref.steps())
      throw NumericalError("the Lyapunov copy is out of step with its reference");
    if (copy.steps() % every != 0) return;
    const WorldSnapshot a = ref.snapshot();
    const WorldSnapshot b = aligned(a, copy.snapshot(), reduction);
    const double d = snapshot_distance(ref.config(), a, b, SymmetryReduction::None);
    if (!(d > 0) || !std::isfinite(d))
      throw NumericalError(fmt::format("the Lyapunov copies {} at t = {} s",
                                       d > 0 ? "separated without bound" : "coincide",
                                       ref.time()));
    if (ref.time() - o.interval >= o.start - 1e-9) logs.push_back(std::log(d / o.d0));
    copy.restore(between(a, b, o.d0 / d));
  }

  // Slope of the least-squares line through the cumulative growth over
  // intervals [first, last): for a cycle, the separation along the flow
  // swings with the phase and the end points would carry that swing.
  double slope(std::size_t first, std::size_t last) const {
    double cum = 0;
    for (std::size_t k = 0; k < first; ++k) cum += logs[k];
    // Points (t, L) at the start of the range and after each interval.
    std::vector<double> t{0.0}, y{cum};
    for (std::size_t k = first; k < last; ++k) {
      cum += logs[k];
      t.push_back(static_cast<double>(k - first + 1) * o.interval);
      y.push_back(cum);
    }
    const double n = static_cast<double>(t.size());
    const double tm = std::accumulate(t.begin(), t.end(), 0.0) / n;
    const double ym = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      sxy += (t[i] - tm) * (y[i] - ym);
      sxx += (t[i] - tm) * (t[i] - tm);
    }
    return sxy / sxx;
  }

  ClosedLoopLyapunovResult result() const {
    ClosedLoopLyapunovResult r;
    r.reduction = reduction;
    r.renormalisations = static_cast<int>(logs.size());
    r.log_growth = logs;
    if (logs.empty()) return r;
    r.exponent = slope(0, logs.size());
    const std::size_t per = logs.size() / static_cast<std::size_t>(o.blocks);
    if (per < 2) return r;
    // Equal blocks; a remainder at the start is left out of the errors only.
    const std::size_t skip = logs.size() - per * static_cast<std::size_t>(o.blocks);
    for (int b = 0; b < o.blocks; ++b) {
      const std::size_t first = skip + per * static_cast<std::size_t>(b);
      r.block_exponents.push_back(slope(first, first + per));
    }
    const double mean = std::accumulate(r.block_exponents.begin(), r.block_exponents.end(), 0.0) /
                        o.blocks;
    double var = 0;
    for (double x : r.block_exponents) var += (x - mean) * (x - mean);
    r.standard_error = std::sqrt(var / (o.blocks - 1) / o.blocks);
    return r;
  }
};

ClosedLoopLyapunov::ClosedLoopLyapunov(const World& reference,
                                       const ClosedLoopLyapunovOptions& options)
    : impl_(std::make_unique<Impl>(reference, options)) {}
ClosedLoopLyapunov::~ClosedLoopLyapunov() = default;
void ClosedLoopLyapunov::after_step(const World& reference) { impl_->after_step(reference); }
ClosedLoopLyapunovResult ClosedLoopLyapunov::result() const { return impl_->result(); }

}  // namespace stsp::robot
