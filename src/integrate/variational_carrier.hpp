#pragma once
// Private to the variational flow: what each carrier keeps and does.
#include <memory>
#include <vector>

#include "stsp/integrate/variational_flow.hpp"

namespace stsp {

struct VariationalFlow::Carrier {
  virtual ~Carrier() = default;
  // Arguments already checked by VariationalFlow.
  virtual void reset(double t0, ConstVecRef x0, const Mat& V0, bool with_parameter) = 0;
  virtual void advance(double t1, std::vector<Mat>* factors) = 0;

  // The flow at time t, written by the carrier after every call.
  double t = 0;
  Vec x, s;
  Mat V;
  double q = 0;
  bool with_parameter = false;
  IntegratorStats totals;
};

namespace detail {
std::unique_ptr<VariationalFlow::Carrier> make_cvodes_carrier(const Model& m,
                                                              const VariationalFlowOptions& o);
// Dopri5 or RKF78 (Boost.Odeint).
std::unique_ptr<VariationalFlow::Carrier> make_runge_kutta_carrier(
    const Model& m, const VariationalFlowOptions& o);
}  // namespace detail

}  // namespace stsp
