#include "stsp/model/reference_models.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp {

namespace {

[[noreturn]] void unknown(const Model& m, const std::string& name) {
  throw InputError(fmt::format("unknown parameter '{}' of model '{}' (known: {})", name, m.name(),
                               fmt::join(m.parameter_names(), ", ")));
}

void require_finite(const std::string& name, double v) {
  if (!std::isfinite(v)) throw InputError(fmt::format("parameter {} = {} is not finite", name, v));
}

}  // namespace

// ---------------------------------------------------------------- Stuart-Landau
StuartLandau::StuartLandau(double lambda, double omega) : lambda_(lambda), omega_(omega) {
  require_finite("lambda", lambda);
  require_finite("omega", omega);
}

Vec StuartLandau::default_initial_state() const { return Vec::Constant(2, 0.1); }

void StuartLandau::rhs(double, ConstVecRef s, VecRef f) const {
  const double x = s[0], y = s[1], r2 = x * x + y * y;
  f[0] = lambda_ * x - omega_ * y - r2 * x;
  f[1] = omega_ * x + lambda_ * y - r2 * y;
}

void StuartLandau::jacobian(double, ConstVecRef s, MatRef J) const {
  const double x = s[0], y = s[1];
  J(0, 0) = lambda_ - 3 * x * x - y * y;
  J(0, 1) = -omega_ - 2 * x * y;
  J(1, 0) = omega_ - 2 * x * y;
  J(1, 1) = lambda_ - x * x - 3 * y * y;
}

double StuartLandau::parameter(const std::string& name) const {
  if (name == "lambda") return lambda_;
  if (name == "omega") return omega_;
  unknown(*this, name);
}

void StuartLandau::set_parameter(const std::string& name, double value) {
  require_finite(name, value);
  if (name == "lambda") lambda_ = value;
  else if (name == "omega") omega_ = value;
  else unknown(*this, name);
}

void StuartLandau::parameter_derivative(const std::string& name, double, ConstVecRef s,
                                        VecRef d) const {
  if (name == "lambda") d << s[0], s[1];
  else if (name == "omega") d << -s[1], s[0];
  else unknown(*this, name);
}

// ---------------------------------------------------------------- van der Pol
VanDerPol::VanDerPol(double mu) : mu_(mu) { require_finite("mu", mu); }

Vec VanDerPol::default_initial_state() const { return (Vec(2) << 2.0, 0.0).finished(); }

void VanDerPol::rhs(double, ConstVecRef s, VecRef f) const {
  f[0] = s[1];
  f[1] = mu_ * (1.0 - s[0] * s[0]) * s[1] - s[0];
}

void VanDerPol::jacobian(double, ConstVecRef s, MatRef J) const {
  J(0, 0) = 0.0;
  J(0, 1) = 1.0;
  J(1, 0) = -2.0 * mu_ * s[0] * s[1] - 1.0;
  J(1, 1) = mu_ * (1.0 - s[0] * s[0]);
}

double VanDerPol::parameter(const std::string& name) const {
  if (name == "mu") return mu_;
  unknown(*this, name);
}

void VanDerPol::set_parameter(const std::string& name, double value) {
  require_finite(name, value);
  if (name == "mu") mu_ = value;
  else unknown(*this, name);
}

void VanDerPol::parameter_derivative(const std::string& name, double, ConstVecRef s,
                                     VecRef d) const {
  if (name != "mu") unknown(*this, name);
  d << 0.0, (1.0 - s[0] * s[0]) * s[1];
}

// ---------------------------------------------------------------- Lorenz
Lorenz::Lorenz(double sigma, double rho, double beta) : sigma_(sigma), rho_(rho), beta_(beta) {
  require_finite("sigma", sigma);
  require_finite("rho", rho);
  require_finite("beta", beta);
}

Vec Lorenz::default_initial_state() const { return (Vec(3) << 1.0, 1.0, 1.0).finished(); }

void Lorenz::rhs(double, ConstVecRef s, VecRef f) const {
  f[0] = sigma_ * (s[1] - s[0]);
  f[1] = s[0] * (rho_ - s[2]) - s[1];
  f[2] = s[0] * s[1] - beta_ * s[2];
}

void Lorenz::jacobian(double, ConstVecRef s, MatRef J) const {
  J << -sigma_, sigma_, 0.0,
       rho_ - s[2], -1.0, -s[0],
       s[1], s[0], -beta_;
}

double Lorenz::rhs_tangent(double, ConstVecRef s, const Eigen::Ref<const Mat>& S, VecRef f,
                           MatRef dS) const {
  // Through raw column pointers: Ref's run-time strides made each entry an
  // index computation, two thirds of the Lorenz spectrum's instructions.
  const double x = s[0], y = s[1], z = s[2];
  f[0] = sigma_ * (y - x);
  f[1] = x * (rho_ - z) - y;
  f[2] = x * y - beta_ * z;
  const double a = rho_ - z;
  const double* in = S.data();
  double* out = dS.data();
  const Eigen::Index si = S.outerStride(), so = dS.outerStride();
  for (Eigen::Index j = 0; j < S.cols(); ++j, in += si, out += so) {
    const double v0 = in[0], v1 = in[1], v2 = in[2];
    out[0] = sigma_ * (v1 - v0);
    out[1] = a * v0 - v1 - x * v2;
    out[2] = y * v0 + x * v1 - beta_ * v2;
  }
  return -(sigma_ + 1.0 + beta_);
}

double Lorenz::parameter(const std::string& name) const {
  if (name == "sigma") return sigma_;
  if (name == "rho") return rho_;
  if (name == "beta") return beta_;
  unknown(*this, name);
}

void Lorenz::set_parameter(const std::string& name, double value) {
  require_finite(name, value);
  if (name == "sigma") sigma_ = value;
  else if (name == "rho") rho_ = value;
  else if (name == "beta") beta_ = value;
  else unknown(*this, name);
}

void Lorenz::parameter_derivative(const std::string& name, double, ConstVecRef s,
                                  VecRef d) const {
  if (name == "sigma") d << s[1] - s[0], 0.0, 0.0;
  else if (name == "rho") d << 0.0, s[0], 0.0;
  else if (name == "beta") d << 0.0, 0.0, -s[2];
  else unknown(*this, name);
}

// ---------------------------------------------------------------- Bautin
Bautin::Bautin(double lambda, double omega) : lambda_(lambda), omega_(omega) {
  require_finite("lambda", lambda);
  require_finite("omega", omega);
}

Vec Bautin::default_initial_state() const { return (Vec(2) << 1.0, 0.0).finished(); }

void Bautin::rhs(double, ConstVecRef s, VecRef f) const {
  const double x = s[0], y = s[1], r2 = x * x + y * y;
  const double g = lambda_ + r2 - r2 * r2;
  f[0] = g * x - omega_ * y;
  f[1] = omega_ * x + g * y;
}

void Bautin::jacobian(double, ConstVecRef s, MatRef J) const {
  const double x = s[0], y = s[1], r2 = x * x + y * y;
  const double g = lambda_ + r2 - r2 * r2, dg = 2.0 * (1.0 - 2.0 * r2);  // dg/dx = dg * x
  J(0, 0) = g + dg * x * x;
  J(0, 1) = -omega_ + dg * x * y;
  J(1, 0) = omega_ + dg * x * y;
  J(1, 1) = g + dg * y * y;
}

double Bautin::parameter(const std::string& name) const {
  if (name == "lambda") return lambda_;
  if (name == "omega") return omega_;
  unknown(*this, name);
}

void Bautin::set_parameter(const std::string& name, double value) {
  require_finite(name, value);
  if (name == "lambda") lambda_ = value;
  else if (name == "omega") omega_ = value;
  else unknown(*this, name);
}

void Bautin::parameter_derivative(const std::string& name, double, ConstVecRef s, VecRef d) const {
  if (name == "lambda") d << s[0], s[1];
  else if (name == "omega") d << -s[1], s[0];
  else unknown(*this, name);
}

BogdanovTakens::BogdanovTakens(double beta1, double beta2) : beta1_(beta1), beta2_(beta2) {
  require_finite("beta1", beta1);
  require_finite("beta2", beta2);
}

Vec BogdanovTakens::default_initial_state() const { return (Vec(2) << -1.0, 0.0).finished(); }

void BogdanovTakens::rhs(double, ConstVecRef s, VecRef f) const {
  const double x = s[0], y = s[1];
  f[0] = y;
  f[1] = beta1_ + beta2_ * y + x * x + x * y;
}

void BogdanovTakens::jacobian(double, ConstVecRef s, MatRef J) const {
  const double x = s[0], y = s[1];
  J(0, 0) = 0.0;
  J(0, 1) = 1.0;
  J(1, 0) = 2.0 * x + y;
  J(1, 1) = beta2_ + x;
}

double BogdanovTakens::parameter(const std::string& name) const {
  if (name == "beta1") return beta1_;
  if (name == "beta2") return beta2_;
  unknown(*this, name);
}

void BogdanovTakens::set_parameter(const std::string& name, double value) {
  require_finite(name, value);
  if (name == "beta1") beta1_ = value;
  else if (name == "beta2") beta2_ = value;
  else unknown(*this, name);
}

void BogdanovTakens::parameter_derivative(const std::string& name, double, ConstVecRef s,
                                          VecRef d) const {
  if (name == "beta1") d << 0.0, 1.0;
  else if (name == "beta2") d << 0.0, s[1];
  else unknown(*this, name);
}

}  // namespace stsp
