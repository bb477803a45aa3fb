#pragma once
// A Lyapunov spectrum against a reference path at the same duration, start
// and tolerances (the default error control against the strict one, tangent
// vectors as strictly error-controlled as the state; the state+columns
// control against the default). Every exponent within `tolerance`, in
// Gram-Schmidt order except the degenerate -1/T_u ones of U_max = 1 (their
// order among themselves is arbitrary), which are compared as a set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "stsp/lyapunov/spectrum.hpp"

namespace stsp_test {

// The default path against one reference; `fewer_steps`: the default's
// steps must be below this fraction of the reference's.
inline void expect_spectrum_of_path(const stsp::Model& m, const stsp::LyapunovResult& a,
                                    const stsp::LyapunovOptions& reference, double tolerance,
                                    double fewer_steps) {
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
  // What the default is for: fewer steps.
  EXPECT_LT(static_cast<double>(a.stats.steps), fewer_steps * static_cast<double>(b.stats.steps))
      << a.stats.steps << " vs " << b.stats.steps;
}

inline void expect_default_error_control_keeps_spectrum(const stsp::Model& m,
                                                        double tolerance) {
  stsp::LyapunovOptions fast;  // the defaults, with the command line's integrator
  fast.integrator.method = stsp::Method::Dopri5;
  const auto a = stsp::lyapunov_spectrum(m, m.default_initial_state(), fast);
  stsp::LyapunovOptions strict = fast;
  strict.error_control = stsp::ErrorControl::StateAndTangents;
  strict.tangent_tolerance = 1.0;
  expect_spectrum_of_path(m, a, strict, tolerance, 0.65);
}

}  // namespace stsp_test
