// The report layer's records of the robot: the CLI writes its tables to the
// column lists, the Python module builds its dicts from the records, so the
// two must name the same columns in the same order.
#include <gtest/gtest.h>

#include <algorithm>

#include "stsp/report/robot.hpp"
#include "stsp/robot/world.hpp"

namespace {

using namespace stsp;

TEST(RobotRecords, SampleRecordHasTheSeriesColumnsInOrder) {
  robot::WorldConfig c;
  c.robots.assign(2, robot::RobotConfig{});
  robot::World w(c);
  w.step();
  for (int i = 0; i < w.robot_count(); ++i) {
    const auto r = report::robot_sample_record(w, i);
    EXPECT_EQ(r.names(), report::robot_sample_columns());
    EXPECT_EQ(std::get<std::int64_t>(*r.find("robot")), i + 1);
    EXPECT_DOUBLE_EQ(std::get<double>(*r.find("t")), w.time());
    EXPECT_DOUBLE_EQ(std::get<double>(*r.find("phi3")), w.robot(i).network[8]);
  }
}

TEST(RobotRecords, FailureRecordIsAPrefixOfTheSummaryColumns) {
  const auto all = report::robot_summary_columns();
  report::RobotRunId id{"C1", StspParameters{}, "circle", "open", "spring"};
  const auto failed = report::robot_failure_record(id, "blew up").names();
  ASSERT_LT(failed.size(), all.size());
  EXPECT_TRUE(std::equal(failed.begin(), failed.end(), all.begin()));
  EXPECT_EQ(std::get<std::string>(*report::robot_failure_record(id, "blew up").find("status")),
            "failed: blew up");
}

TEST(RobotRecords, TransportFollowsTheMsdExponent) {
  robot::RunSummary s;
  s.distance = 10;
  for (auto [exponent, name] : {std::pair{1.9, "ballistic"}, std::pair{1.0, "diffusive"},
                                std::pair{0.1, "bounded"}}) {
    s.msd.exponent = exponent;
    EXPECT_EQ(report::transport(s), name);
  }
  s.distance = 0;
  EXPECT_EQ(report::transport(s), "at rest");
  EXPECT_EQ(report::paper_transport("snake"), "ballistic");
  EXPECT_EQ(report::paper_transport("torus"), "bounded");
}

}  // namespace
