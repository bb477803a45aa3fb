// Signal analysis on constructed series with known answers: mean squared
// displacement exponents, periods from crossings and spectra, waveform
// matching up to a cyclic shift.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/signal/msd.hpp"
#include "stsp/signal/period.hpp"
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
