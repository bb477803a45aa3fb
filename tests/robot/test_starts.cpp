// Coexisting embodied modes: at S1 the robot circles from the default start,
// and a ramp from S2, or other starts, find a symmetry-broken snake beside it.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/core/error.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/robot/starts.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

WorldConfig at(const std::string& name) {
  WorldConfig c;
  c.robots.front().network = select_presets(load_presets(), name).front().apply();
  return c;
}

SurveyOptions short_runs(double t_end, double transient) {
  SurveyOptions o;
  o.t_end = t_end;
  o.transient = transient;
  o.tau_min = 1;
  o.tau_max = 0.25 * (t_end - transient);
  return o;
}

}  // namespace

TEST(CoexistingModes, S1SnakeLiesNextToTheCircle) {
  const auto c = at("S1");
  const RobotStart home{OpenNetwork(c.robots.front().network).default_initial_state(), 0.0};
  // From the default start: the circle.
  auto o = short_runs(160, 60);
  const auto circle = survey_starts(c, {home}, o).front();
  ASSERT_TRUE(circle.failure.empty()) << circle.failure;
  EXPECT_EQ(mode_name(circle.mode.mode), "circle") << circle.mode.reason;
  EXPECT_EQ(symmetry_name(circle.mode.symmetry), "Z3");
  // The paper's way: start at S2 (240, 380) and move to S1 (250, 530).
  o = short_runs(250, 120);
  ParameterRamp ramp;
  ramp.w0_from = 240;
  ramp.z0_from = 380;
  ramp.duration = 100;
  o.ramp = ramp;
  const auto snake = survey_starts(c, {home}, o).front();
  ASSERT_TRUE(snake.failure.empty()) << snake.failure;
  const auto& m = snake.mode;
  EXPECT_EQ(mode_name(m.mode), "snake") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "2+1") << m.reason;
  EXPECT_NEAR(m.period, 1.628, 0.005);
  // Two weights alternate with equal up-times, the third is held low.
  int held = -1;
  for (int i = 0; i < 3; ++i)
    if (m.weights[static_cast<std::size_t>(i)].amplitude < 0.05) held = i;
  ASSERT_GE(held, 0);
  EXPECT_NEAR(m.weights[static_cast<std::size_t>(held)].mean, -0.19, 0.01);
  const auto& a = m.weights[static_cast<std::size_t>((held + 1) % 3)];
  const auto& b = m.weights[static_cast<std::size_t>((held + 2) % 3)];
  EXPECT_NEAR(a.uptime, b.uptime, 0.01);
  EXPECT_FALSE(same_mode(circle.mode, m));
}

TEST(CoexistingModes, SurveysDoNotDependOnThreads) {
  const auto c = at("S1");
  const auto starts = random_robot_starts(c.robots.front().network, 4, 7);
  auto o = short_runs(40, 10);
  const auto one = survey_starts(c, starts, o);
  o.threads = 2;
  const auto two = survey_starts(c, starts, o);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].mode.reason, two[k].mode.reason);
    EXPECT_EQ(one[k].summary.distance, two[k].summary.distance);
  }
}

TEST(CoexistingModes, RandomStartsAreSeededAndInsideTheInvariantBox) {
  const auto p = at("chaos-U4").robots.front().network;
  const auto a = random_robot_starts(p, 5, 3), b = random_robot_starts(p, 5, 3),
             c = random_robot_starts(p, 5, 4);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].network, b[k].network);
    EXPECT_EQ(a[k].heading, b[k].heading);
    EXPECT_NE(a[k].heading, c[k].heading);
    EXPECT_GE(a[k].heading, 0.0);
    EXPECT_LT(a[k].heading, 2 * M_PI);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(a[k].network[3 + i], 1.0);
      EXPECT_LE(a[k].network[3 + i], p.umax);
      EXPECT_GE(a[k].network[6 + i], 0.0);
      EXPECT_LE(a[k].network[6 + i], 1.0);
    }
  }
  // A start's text reads back to the same doubles.
  const auto text = start_text(a[0].network);
  EXPECT_EQ(std::count(text.begin(), text.end(), ','), 8);
  EXPECT_EQ(std::stod(text.substr(0, text.find(','))), a[0].network[0]);
  EXPECT_THROW(random_robot_starts(p, 0, 1), InputError);
}

TEST(CoexistingModes, RampsAreChecked) {
  ParameterRamp r;
  r.w0_from = 240;
  r.z0_from = 380;
  r.duration = -5;
  EXPECT_THROW(r.validate(), InputError);
  r.duration = 10;
  r.start = 2;
  EXPECT_EQ(r.at(0, 250, 530), (std::array<double, 2>{240, 380}));
  EXPECT_EQ(r.at(7, 250, 530), (std::array<double, 2>{245, 455}));
  EXPECT_EQ(r.at(12, 250, 530), (std::array<double, 2>{250, 530}));
}
