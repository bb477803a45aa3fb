#include "stsp/model/model.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp {

namespace {

// Calls use(J) with the model's Jacobian, on the stack up to dim 16: the
// default divergence and tangent product run in every variational step.
template <class Use>
double with_jacobian(const Model& m, double t, ConstVecRef x, Use use) {
  const int n = m.dim();
  if (n <= 16) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16> J(n, n);
    m.jacobian(t, x, J);
    return use(J);
  }
  Mat J(n, n);
  m.jacobian(t, x, J);
  return use(J);
}

}  // namespace

double Model::divergence(double t, ConstVecRef x) const {
  return with_jacobian(*this, t, x, [](const auto& J) { return J.trace(); });
}

double Model::rhs_tangent(double t, ConstVecRef x, const Eigen::Ref<const Mat>& S, VecRef f,
                          MatRef dS) const {
  rhs(t, x, f);
  return with_jacobian(*this, t, x, [&](const auto& J) {
    dS.noalias() = J.lazyProduct(S);
    return J.trace();
  });
}

void Model::check_state(ConstVecRef x, const std::string& what) const {
  if (x.size() != dim()) {
    throw InputError(fmt::format("{} has {} components, model '{}' needs {}", what, x.size(),
                                 name(), dim()));
  }
  const auto names = state_names();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError(fmt::format("{}: {} = {} is not finite", what, names[i], x[i]));
    }
  }
}

namespace {
double step_for(double v, double rel) { return rel * std::max(1.0, std::abs(v)); }
}  // namespace

Mat finite_difference_jacobian(const Model& m, double t, ConstVecRef x, double rel_step) {
  const int n = m.dim();
  Mat J(n, n);
  Vec xp = x, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = step_for(x[j], rel_step);
    xp[j] = x[j] + h;
    m.rhs(t, xp, fp);
    xp[j] = x[j] - h;
    m.rhs(t, xp, fm);
    xp[j] = x[j];
    J.col(j) = (fp - fm) / (2.0 * h);
  }
  return J;
}

Vec finite_difference_parameter_derivative(const Model& m, const std::string& p, double t,
                                           ConstVecRef x, double rel_step) {
  auto mm = m.clone();
  const double p0 = m.parameter(p);
  const double h = step_for(p0, rel_step);
  Vec f0(m.dim()), f1(m.dim()), f2(m.dim());
  mm->rhs(t, x, f0);
  try {
    mm->set_parameter(p, p0 - h);
  } catch (const InputError&) {
    // p0 sits on the edge of the valid range (e.g. U_max = 1): use the
    // second-order one-sided formula (-3 f(p) + 4 f(p+h) - f(p+2h)) / 2h.
    mm->set_parameter(p, p0 + h);
    mm->rhs(t, x, f1);
    mm->set_parameter(p, p0 + 2 * h);
    mm->rhs(t, x, f2);
    return (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h);
  }
  mm->rhs(t, x, f1);
  mm->set_parameter(p, p0 + h);
  mm->rhs(t, x, f2);
  return (f2 - f1) / (2.0 * h);
}

}  // namespace stsp
