#pragma once
// A Lyapunov spectrum against a reference path at the same duration, start
// and tolerances (the default, RKF78 with its tangent vectors at 50x the
// tolerances, against Dopri5's strict path, tangent vectors as strictly
// error-controlled as the state, and against Dopri5's default, the path
// before RKF78 was; the state+columns control against Dopri5's default).
// Every exponent within `tolerance`, in
// Gram-Schmidt order except the degenerate -1/T_u ones of U_max = 1 (their
// order among themselves is arbitrary), which are compared as a set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "stsp/lyapunov/spectrum.hpp"

namespace stsp_test {

// The default path against one reference; `fewer_rhs`: the default's
// right-hand sides (of the augmented system: the cost, whatever the method)
// must be below this fraction of the reference's.
inline void expect_spectrum_of_path(const stsp::Model& m, const stsp::LyapunovResult& a,
                                    const stsp::LyapunovOptions& reference, double tolerance,
                                    double fewer_rhs) {
  const auto b = stsp::lyapunov_spectrum(m, m.default_initial_state(), reference);
  ASSERT_EQ(a.exponents.size(), b.exponents.size());
  const double rate = 1.0 / m.parameter("tu");
  auto degenerate = [&](double l) { return m.parameter("umax") == 1 && std::abs(l + rate) < 0.01; };
  std::vector<double> set_a, set_b;
  for (std::size_t i = 0; i < a.exponents.size(); ++i) {
    if (degenerate(b.exponents[i])) {
      set_a.push_back(a.exponents[i]);
      set_b.push_back(b.exponents[i]);
      continue;
    }
    EXPECT_NEAR(a.exponents[i], b.exponents[i], tolerance) << "exponent " << i + 1;
  }
  EXPECT_EQ(set_b.size(), m.parameter("umax") == 1 ? 3u : 0u);
  std::sort(set_a.begin(), set_a.end());
  std::sort(set_b.begin(), set_b.end());
  for (std::size_t i = 0; i < set_a.size(); ++i)
    EXPECT_NEAR(set_a[i], set_b[i], tolerance) << "degenerate exponent " << i + 1 << " of 3";
  EXPECT_EQ(a.verdict, b.verdict);
  EXPECT_NEAR(a.mean_divergence, b.mean_divergence, 1e-6);
  // What the default is for: less work.
  EXPECT_LT(static_cast<double>(a.stats.rhs_evals),
            fewer_rhs * static_cast<double>(b.stats.rhs_evals))
      << a.stats.rhs_evals << " vs " << b.stats.rhs_evals;
}

// The library's defaults against Dopri5's strict path and against Dopri5's
// default control; `liouville`: the default's own check, |sum - mean
// divergence|, must stay below it.
inline void expect_default_error_control_keeps_spectrum(const stsp::Model& m, double tolerance,
                                                        double liouville) {
  const stsp::LyapunovOptions fast;
  ASSERT_EQ(fast.integrator.method, stsp::Method::Rkf78);
  const auto a = stsp::lyapunov_spectrum(m, m.default_initial_state(), fast);
  EXPECT_LT(std::abs(a.sum - a.mean_divergence), liouville);
  stsp::LyapunovOptions dopri5 = fast;
  dopri5.integrator.method = stsp::Method::Dopri5;
  {
    SCOPED_TRACE("against Dopri5's default control");
    expect_spectrum_of_path(m, a, dopri5, tolerance, 0.65);
  }
  stsp::LyapunovOptions strict = dopri5;
  strict.error_control = stsp::ErrorControl::StateAndTangents;
  strict.tangent_tolerance = 1.0;
  {
    SCOPED_TRACE("against Dopri5's strict path");
    expect_spectrum_of_path(m, a, strict, tolerance, 0.4);
  }
}

}  // namespace stsp_test
