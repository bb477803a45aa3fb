// One measured run serves the summary, the start survey, continuation stages
// and noise ramps: the same world measured through any of them gives the
// same numbers, and a noise ramp continues its levels' states.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/model/presets.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/noise_ramp.hpp"
#include "stsp/robot/starts.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

WorldConfig at(const std::string& name, int robots = 1) {
  WorldConfig c;
  c.layout = open_layout(true, robots);
  RobotConfig r;
  r.network = select_presets(load_presets(), name).front().apply();
  c.robots.assign(static_cast<std::size_t>(robots), r);
  return c;
}

// The MSD lags are the stage's defaults: a 40th of the window (at most 10 s)
// and a quarter of it.
StageOptions stage(double settle, double measure) {
  StageOptions s;
  s.settle = settle;
  s.measure = measure;
  return s;
}

}  // namespace

TEST(MeasuredRun, StageAndSurveyAgreeOnTheDefaultStart) {
  const WorldConfig c = at("S1");
  const StageResult st = run_stage(c, nullptr, stage(20, 40));
  ASSERT_TRUE(st.failure.empty()) << st.failure;
  SurveyOptions so;
  so.t_end = 60;
  so.transient = 20;
  so.tau_min = 1;
  so.tau_max = 10;
  const RobotStart home{c.robots.front().initial_network, c.robots.front().heading};
  const SurveyRun sv = survey_starts(c, {home}, so).front();
  ASSERT_TRUE(sv.failure.empty()) << sv.failure;
  EXPECT_EQ(st.mode.mode, sv.mode.mode);
  EXPECT_EQ(st.mode.reason, sv.mode.reason);  // the classifier's evidence, every number
  EXPECT_EQ(std::isnan(st.mode.period), std::isnan(sv.mode.period));
  if (!std::isnan(sv.mode.period)) {
    EXPECT_EQ(st.mode.period, sv.mode.period);
  }
  EXPECT_EQ(st.summary.distance, sv.summary.distance);
  EXPECT_EQ(st.summary.msd.exponent, sv.summary.msd.exponent);
}

TEST(MeasuredRun, EveryRobotIsSummarisedInOrder) {
  const WorldConfig c = at("S1", 2);
  MeasureOptions o;
  o.transient = 5;
  o.t_end = 25;
  o.tau_min = 0.5;
  o.tau_max = 5;
  o.every_robot = true;
  World w(c);
  const MeasuredRun m = measure_run(w, c, o);
  ASSERT_EQ(m.summaries.size(), 2u);
  ASSERT_EQ(m.modes.size(), 2u);
  EXPECT_FALSE(m.lyapunov.has_value());
  for (std::size_t r = 0; r < 2; ++r) {
    const RunSummary s = summarise(m.record.tracks[r], 5, 0.5, 5);
    EXPECT_EQ(m.summaries[r].distance, s.distance) << "robot " << r + 1;
    EXPECT_EQ(m.summaries[r].window, s.window);
  }
  EXPECT_NEAR(w.time(), 25, 1e-9);
  o.every_robot = false;
  World w1(c);
  EXPECT_EQ(measure_run(w1, c, o).summaries.size(), 1u);
}

TEST(NoiseRamp, LevelsContinueTheStateAndReportWhereTheModeIsLost) {
  const WorldConfig c = at("S1");
  NoiseRampOptions o;
  o.start = stage(20, 40);
  o.level = stage(10, 20);
  o.sigmas = {0.0, 0.05};
  const NoiseRampResult r = noise_ramp(c, nullptr, o);
  ASSERT_EQ(r.levels.size(), 3u);
  for (const auto& l : r.levels) ASSERT_TRUE(l.result.failure.empty()) << l.result.failure;
  // Each level starts where the one before ended.
  EXPECT_NEAR(r.levels[1].result.start_time, 60, 1e-9);
  EXPECT_NEAR(r.levels[2].result.start_time, 90, 1e-9);
  EXPECT_EQ(r.levels[2].sigma, 0.05);
  // `lost` is the first level whose mode is not level 0's.
  std::optional<std::size_t> lost;
  for (std::size_t k = 1; k < r.levels.size() && !lost; ++k)
    if (!same_mode(r.levels[k].result.mode, r.levels[0].result.mode)) lost = k;
  EXPECT_EQ(r.lost, lost);
  EXPECT_EQ(r.kept_up_to, lost ? r.levels[*lost - 1].sigma : 0.05);
  EXPECT_NE(report::noise_ramp_summary("S1", 1, r).find("S1 seed 1: starting mode "),
            std::string::npos);
}

TEST(NoiseRamp, NamesTheLevelWhereTheModeWasLost) {
  NoiseRampResult r;
  NoiseLevel l0, l1, l2;
  l0.result.mode.mode = Mode::Circle;
  l0.result.mode.symmetry = WeightSymmetry::Z3;
  l0.result.mode.period = 4.4;
  l1 = l0;
  l1.sigma = 0.1;
  l2.sigma = 0.2;
  l2.result.mode.mode = Mode::Snake;
  r.levels = {l0, l1, l2};
  r.lost = 2;
  r.kept_up_to = 0.1;
  EXPECT_EQ(report::noise_ramp_summary("S1", 7, r),
            "S1 seed 7: starting mode circle Z3 T 4.4000 s; lost at sigma 0.2 (kept up to 0.1), "
            "becomes snake " +
                symmetry_name(l2.result.mode.symmetry));
}
