// Long runs of the closed loop (CTest label "long"): the Lyapunov exponent
// at two steps over 600 s, and the coexisting modes that slow ramps and
// random starts reach.
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/starts.hpp"
#include "stsp/robot/summary.hpp"

using namespace stsp;
using namespace stsp::robot;
using stsp_test::exponent;
using stsp_test::loop;

// The paper: the chaos survives a smaller step. Both chaotic sets from the
// default start, at the default step and at half of it, over 600 s.
TEST(ClosedLoopLyapunovLong, ChaosSurvivesHalfTheStep) {
  for (const char* name : {"chaos-U1b", "chaos-U4"}) {
    std::array<ClosedLoopLyapunovResult, 2> r;
    for (int half = 0; half < 2; ++half) {
      auto c = loop(name);
      c.dt = half ? 0.0005 : 0.001;
      r[static_cast<std::size_t>(half)] = exponent(c, 60, 660);
      SCOPED_TRACE(std::string(name) + (half ? " dt/2" : " dt"));
      const auto& x = r[static_cast<std::size_t>(half)];
      EXPECT_GT(x.exponent, 3 * x.standard_error) << x.exponent << " ± " << x.standard_error;
    }
    // The two steps agree within their errors.
    EXPECT_LT(std::abs(r[0].exponent - r[1].exponent),
              3 * std::hypot(r[0].standard_error, r[1].standard_error))
        << name << ": " << r[0].exponent << " vs " << r[1].exponent;
  }
}

TEST(ClosedLoopLyapunovLong, C1AgreesAtHalfTheStep) {
  auto c = loop("C1");
  c.dt = 0.0005;
  const auto r = exponent(c, 20, 140);
  EXPECT_LT(std::abs(r.exponent), 3 * r.standard_error) << r.exponent << " ± " << r.standard_error;
}

// The slow ramp S2 (240, 380) -> S1 (250, 530) over 1500 s ends in the
// symmetry-broken snake; of 32 random starts at S1 some find it next to the
// circle (2 of 32 with seed 1, none of the first 8).
TEST(CoexistingModesLong, TheSlowRampAndRandomStartsFindTheS1Snake) {
  const auto c = loop("S1");
  SurveyOptions o;
  o.t_end = 1800;
  o.transient = 1560;
  o.tau_min = 5;
  o.tau_max = 60;
  ParameterRamp ramp;
  ramp.w0_from = 240;
  ramp.z0_from = 380;
  ramp.duration = 1500;
  o.ramp = ramp;
  const RobotStart home{OpenNetwork(c.robots.front().network).default_initial_state(), 0.0};
  const auto r = survey_starts(c, {home}, o).front();
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_EQ(mode_name(r.mode.mode), "snake") << r.mode.reason;
  EXPECT_EQ(symmetry_name(r.mode.symmetry), "2+1");
  EXPECT_NEAR(r.mode.period, 1.628, 0.005);
  EXPECT_GT(r.summary.msd.exponent, 1.5);

  SurveyOptions s;
  s.t_end = 300;
  s.transient = 60;
  s.tau_min = 5;
  s.tau_max = 60;
  s.threads = 2;
  const auto runs = survey_starts(c, random_robot_starts(c.robots.front().network, 32, 1), s);
  bool circle = false, snake = false;
  for (const auto& g : distinct_modes(runs)) {
    const auto& m = runs[g.example].mode;
    circle = circle || mode_name(m.mode) == "circle";
    snake = snake || (mode_name(m.mode) == "snake" && std::abs(m.period - 1.628) < 0.005);
  }
  EXPECT_TRUE(circle);
  EXPECT_TRUE(snake);
}
