// The robot scan's bookkeeping: which sweeps disagree, and how a point's
// record shows it. The physics of continuation is checked end to end in
// tests/tools/test_robot_scan.cpp.
#include <gtest/gtest.h>

#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/continuation.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

SweepCell cell(Mode m, WeightSymmetry s, double period, int from) {
  SweepCell c;
  c.result.mode.mode = m;
  c.result.mode.symmetry = s;
  c.result.mode.period = period;
  c.from = from;
  return c;
}

std::string text_of(const report::Record& r, const std::string& column) {
  const Cell* c = r.find(column);
  if (!c || std::holds_alternative<std::monostate>(*c)) return "";
  return std::get<std::string>(*c);
}

TEST(RobotScan, SweepsDisagreeWhenTheirModesDiffer) {
  RobotScanPoint p;
  p.w0 = 250;
  p.z0 = 530;
  p.up = cell(Mode::Circle, WeightSymmetry::Z3, 4.40, -1);
  p.down = cell(Mode::Snake, WeightSymmetry::TwoPlusOne, 1.63, 5);
  ASSERT_TRUE(hysteresis(p).has_value());
  EXPECT_TRUE(*hysteresis(p));
  const auto r = report::robot_scan_record(p, SweepDirection::Both, false);
  EXPECT_EQ(text_of(r, "hysteresis"), "yes");
  EXPECT_EQ(text_of(r, "mode_up"), "circle");
  EXPECT_EQ(text_of(r, "mode_down"), "snake");
  EXPECT_EQ(text_of(r, "start_from_up"), "default start");
  EXPECT_EQ(text_of(r, "start_from_down"), "index 5");
  // Two circles of different periods are two modes; the same period is one.
  p.down = cell(Mode::Circle, WeightSymmetry::Z3, 4.80, 5);
  EXPECT_TRUE(*hysteresis(p));
  p.down = cell(Mode::Circle, WeightSymmetry::Z3, 4.401, 5);
  EXPECT_FALSE(*hysteresis(p));
  EXPECT_EQ(text_of(report::robot_scan_record(p, SweepDirection::Both, false), "hysteresis"),
            "no");
  // A failed sweep leaves the question open.
  p.down->result.failure = "robot 1 left the world";
  EXPECT_FALSE(hysteresis(p).has_value());
  const auto f = report::robot_scan_record(p, SweepDirection::Both, false);
  EXPECT_EQ(text_of(f, "hysteresis"), "");
  EXPECT_EQ(text_of(f, "status_down"), "failed: robot 1 left the world");
  EXPECT_EQ(text_of(f, "mode_down"), "");
}

TEST(RobotScan, ColumnsOfOneSweepAndOfBoth) {
  const auto one = report::robot_scan_columns(SweepDirection::Up, true);
  EXPECT_EQ(one, (std::vector<std::string>{"w0", "z0", "status", "start_from", "mode",
                                           "weight_symmetry", "mode_period_s", "mean_speed_m_s",
                                           "msd_exponent", "lyap_max", "lyap_max_se"}));
  const auto both = report::robot_scan_columns(SweepDirection::Both, false);
  EXPECT_EQ(both.size(), 3u + 2u * 7u);
  EXPECT_EQ(both[2], "hysteresis");
  EXPECT_EQ(both[3], "status_up");
  EXPECT_EQ(both.back(), "msd_exponent_down");
}

TEST(RobotScan, RefusesARampLongerThanTheSettleTime) {
  WorldConfig c;
  RobotScanOptions o;
  o.stage.settle = 10;
  o.stage.measure = 20;
  o.ramp_time = 11;
  EXPECT_THROW(RobotScan(c, ScanAxis::parse("w0", "190"), ScanAxis::parse("z0", "600"), o),
               InputError);
  o.ramp_time = 10;
  EXPECT_NO_THROW(RobotScan(c, ScanAxis::parse("w0", "190"), ScanAxis::parse("z0", "600"), o));
}

}  // namespace
