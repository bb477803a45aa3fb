// Signal analysis on constructed series with known answers: mean squared
// displacement exponents, periods from crossings and spectra, waveform
// matching up to a cyclic shift.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/signal/msd.hpp"
#include "stsp/signal/period.hpp"
#include "stsp/signal/returns.hpp"
#include "stsp/signal/waveform.hpp"

using namespace stsp;
using namespace stsp::signal;

TEST(Msd, ExponentsOfKnownMotions) {
  const double h = 0.1;
  std::vector<std::array<double, 2>> line, circle, walk;
  stsp::Random rng(1);
  double wx = 0, wy = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    line.push_back({0.3 * t, 0.1 * t});
    circle.push_back({std::cos(t), std::sin(t)});
    wx += rng.normal();
    wy += rng.normal();
    walk.push_back({wx, wy});
  }
  EXPECT_NEAR(fit_msd(line, h, 1, 100).exponent, 2.0, 1e-9);
  EXPECT_NEAR(fit_msd(walk, h, 1, 100).exponent, 1.0, 0.15);
  EXPECT_NEAR(fit_msd(circle, h, 10, 500).exponent, 0.0, 0.15);
  EXPECT_THROW(fit_msd(line, h, 10, 1500), InputError);
}

TEST(Waveform, PeriodsAndWaveformsOfSines) {
  const double period = 1.7, h = 0.01;
  std::vector<double> t;
  std::vector<std::array<double, 3>> a, b;
  for (int k = 0; k < 6000; ++k) {
    t.push_back(k * h);
    const double w = 2 * M_PI * t.back() / period;
    a.push_back({std::sin(w), std::sin(w - 2.1), std::sin(w - 4.2)});
    b.push_back({0.5 * std::sin(w + 1.0), 0.5 * std::sin(w - 1.1), 0.5 * std::sin(w - 3.2)});
  }
  const auto oa = oscillation(t, a), ob = oscillation(t, b);
  EXPECT_NEAR(oa.period.period, period, 1e-4);
  EXPECT_LT(oa.period.jitter, 1e-3);
  EXPECT_NEAR(oa.amplitude, 2.0, 1e-3);
  std::vector<std::vector<double>> x1{{}};
  for (const auto& v : a) x1[0].push_back(v[0]);
  EXPECT_NEAR(spectral_period(x1, h, 0.1, 10), period, 0.01);
  const auto m = match_waveforms(oa.cycle, ob.cycle);
  EXPECT_GT(m.correlation, 0.999);
  // A constant is no oscillation.
  std::vector<std::vector<double>> flat{std::vector<double>(1000, 0.1)};
  EXPECT_TRUE(std::isnan(spectral_period(flat, h, 0.1, 10)));
}

// The section's cubic interpolation puts every return of a cycle sampled at
// h = T/450 on the same point to ~(2 pi h / T)^4; a motion that needs two
// crossings per period repeats after two returns only.
TEST(Returns, ACycleReturnsToOnePointAndAPeriodTwoMotionToTwo) {
  const double period = 4.5, h = 0.01;
  std::vector<double> t;
  std::vector<std::vector<double>> one, two;
  for (int k = 0; k < 30000; ++k) {
    t.push_back(k * h);
    const double w = 2 * M_PI * t.back() / period;
    one.push_back({std::sin(w), std::cos(w), std::sin(2 * w)});
    // x crosses its mid-range twice per period: a big and a small swing.
    two.push_back({std::sin(w) + 0.8 * std::sin(w / 2), std::cos(w / 2), 0.3});
  }
  const auto r1 = section_returns(t, one, 0);
  const auto s1 = return_statistics(r1, 1e-3);
  EXPECT_EQ(s1.period_returns, 1);
  EXPECT_LT(s1.spread, 1e-6);
  EXPECT_NEAR(s1.period, period, 1e-7);
  const auto r2 = section_returns(t, two, 0);
  const auto s2 = return_statistics(r2, 1e-3);
  EXPECT_EQ(s2.period_returns, 2);
  EXPECT_GT(s2.spread_k[0], 0.1);
  EXPECT_NEAR(s2.period, 2 * period, 1e-6);
  // Linear interpolation alone would leave (2 pi h / T)^2 / 8 ~ 2e-5.
  EXPECT_LT(s2.spread_k[1], 1e-6);
}
