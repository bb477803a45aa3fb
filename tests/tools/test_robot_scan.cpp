// `stsp robot-scan` and `stsp robot --noise-ramp` end to end: the state
// carried from point to point (and level to level), the table independent of
// threads and shards, resume, the noise ramp's rows and its critical sigma.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_run.hpp"
#include "scratch.hpp"
#include "stsp/io/csv.hpp"

namespace fs = std::filesystem;

using stsp_test::slurp;

namespace {

using stsp_test::run_cli;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() /
         ("stsp_test_rscan_" + std::to_string(::getpid()) + "_" + name);
}

std::map<std::string, std::vector<std::string>> text_columns(const std::string& csv) {
  const auto table = stsp::CsvTable::parse(csv, "output");
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& name : table.columns()) out[name];
  for (const auto& row : table.rows())
    for (std::size_t i = 0; i < row.size(); ++i) out[table.columns()[i]].push_back(row.text(i));
  return out;
}

// The row file without its header line (a CSV with the column names first).
std::string body(const std::string& rows) { return rows.substr(rows.find('\n') + 1); }

// 2 lines x 3 points around C1, short stages: every point a few periods.
const std::string kGrid =
    "robot-scan --w0 185:195:2 --z0 580:620:3 --settle 5 --measure 70 --ramp-time 5";

TEST(RobotScanCli, TableIsTheSameForAnyThreadCountAndForShardsMerged) {
  const auto one = temp("one.csv"), two = temp("two.csv"), a = temp("a.csv"), b = temp("b.csv"),
             merged = temp("merged.csv");
  for (const auto& f : {one, two, a, b, merged}) fs::remove(f);
  ASSERT_EQ(run_cli(kGrid + " --threads 1 -o " + one.string()).status, 0);
  ASSERT_EQ(run_cli(kGrid + " --threads 2 -o " + two.string()).status, 0);
  const std::string full = slurp(one);
  EXPECT_EQ(slurp(two), full);
  const auto cols = text_columns(body(full));
  ASSERT_EQ(cols.at("mode").size(), 6u);
  // Each line starts afresh and then continues its neighbour, in z0 order.
  EXPECT_EQ(cols.at("start_from"),
            (std::vector<std::string>{"default start", "index 0", "index 1", "default start",
                                      "index 3", "index 4"}));
  for (const auto& s : cols.at("status")) EXPECT_EQ(s, "ok");
  for (const auto& m : cols.at("mode")) EXPECT_FALSE(m.empty());
  ASSERT_EQ(run_cli(kGrid + " --shard 2/2 --threads 1 -o " + b.string()).status, 0);
  ASSERT_EQ(run_cli(kGrid + " --shard 1/2 --threads 1 -o " + a.string()).status, 0);
  ASSERT_EQ(run_cli("robot-scan --merge " + b.string() + " " + a.string() + " -o " +
                    merged.string())
                .status,
            0);
  EXPECT_EQ(slurp(merged), full);
  // Cut in the middle of the fourth row, resumed: the same file, no row twice.
  std::size_t pos = 0;
  for (int k = 0; k < 2 + 3; ++k) pos = full.find('\n', pos) + 1;
  std::ofstream(one, std::ios::binary | std::ios::trunc) << full.substr(0, pos + 9);
  EXPECT_EQ(run_cli(kGrid + " -o " + one.string()).status, 2);  // refuses to overwrite
  ASSERT_EQ(run_cli(kGrid + " --resume -o " + one.string()).status, 0);
  EXPECT_EQ(slurp(one), full);
  // Another settle time is another scan: its resume is refused.
  EXPECT_EQ(run_cli("robot-scan --w0 185:195:2 --z0 580:620:3 --settle 6 --measure 70 "
                    "--ramp-time 5 --resume -o " +
                    one.string())
                .status,
            2);
  EXPECT_EQ(slurp(one), full);
  for (const auto& f : {one, two, a, b, merged}) fs::remove(f);
}

// A continued point is a plain `stsp robot` run from its neighbour's saved
// final state, with the same ramp and window: the same numbers to all digits.
TEST(RobotScanCli, ACellIsARunFromItsNeighboursSavedState) {
  const auto state = temp("state.json");
  fs::remove(state);
  const auto scan = run_cli("robot-scan --w0 190 --z0 590:610:2 --settle 10 --measure 75 "
                            "--ramp-time 5 --precision 15");
  ASSERT_EQ(scan.status, 0) << scan.err;
  const auto cells = text_columns(body(scan.out));
  ASSERT_EQ(cells.at("mode").size(), 2u);
  EXPECT_EQ(cells.at("start_from")[1], "index 0");
  const std::string common = " --t-end 85 --transient 10 --format csv --precision 15";
  const auto first = run_cli("robot --w0 190 --z0 590" + common + " --save-state " +
                             state.string());
  ASSERT_EQ(first.status, 0) << first.err;
  const auto second = run_cli("robot --w0 190 --z0 610 --load-state " + state.string() +
                              " --ramp-from 190,590 --ramp-time 5" + common);
  ASSERT_EQ(second.status, 0) << second.err;
  const auto a = text_columns(first.out), b = text_columns(second.out);
  for (const char* c : {"mode", "weight_symmetry", "mode_period_s", "mean_speed_m_s",
                        "msd_exponent"}) {
    EXPECT_EQ(cells.at(c)[0], a.at(c)[0]) << c;
    EXPECT_EQ(cells.at(c)[1], b.at(c)[0]) << c;
  }
  // The continued point is not the fresh start's run at the same parameters.
  const auto fresh = run_cli("robot --w0 190 --z0 610" + common);
  ASSERT_EQ(fresh.status, 0);
  EXPECT_NE(text_columns(fresh.out).at("mean_speed_m_s")[0], cells.at("mean_speed_m_s")[1]);
  fs::remove(state);
}

TEST(RobotScanCli, BothDirectionsGiveBothSweepsAndTheirAgreement) {
  const auto r = run_cli("robot-scan --w0 190 --z0 590:610:2 --settle 10 --measure 75 "
                         "--ramp-time 5 --direction both");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto c = text_columns(body(r.out));
  EXPECT_EQ(c.at("start_from_up"), (std::vector<std::string>{"default start", "index 0"}));
  EXPECT_EQ(c.at("start_from_down"), (std::vector<std::string>{"index 1", "default start"}));
  // The sweeps' end points start fresh: the upward sweep's first point is the
  // single-direction scan's.
  const auto up = run_cli("robot-scan --w0 190 --z0 590:610:2 --settle 10 --measure 75 "
                          "--ramp-time 5");
  ASSERT_EQ(up.status, 0);
  const auto u = text_columns(body(up.out));
  EXPECT_EQ(c.at("mode_period_s_up"), u.at("mode_period_s"));
  EXPECT_EQ(c.at("mean_speed_m_s_up"), u.at("mean_speed_m_s"));
  for (std::size_t k = 0; k < 2; ++k) {
    const bool differ = c.at("mode_up")[k] != c.at("mode_down")[k] ||
                        c.at("weight_symmetry_up")[k] != c.at("weight_symmetry_down")[k];
    if (differ) {
      EXPECT_EQ(c.at("hysteresis")[k], "yes");
    }
    EXPECT_TRUE(c.at("hysteresis")[k] == "yes" || c.at("hysteresis")[k] == "no");
  }
}

TEST(NoiseRampCli, OneRowPerLevelAndTheCriticalSigmaOfTheRows) {
  const auto r = run_cli("robot --preset C1 --t-end 100 --noise-ramp 0:0.6:3 --hold 150 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto c = text_columns(r.out);
  EXPECT_EQ(c.at("level"), (std::vector<std::string>{"0", "1", "2", "3"}));
  EXPECT_EQ(c.at("sigma"), (std::vector<std::string>{"0", "0", "0.3", "0.6"}));
  EXPECT_EQ(c.at("same_as_start")[0], "yes");
  // Sigma 0 carried over is the same circle.
  EXPECT_EQ(c.at("same_as_start")[1], "yes");
  EXPECT_EQ(c.at("mode")[0], "circle");
  // The summary names the first level whose mode is not the start's.
  const auto& same = c.at("same_as_start");
  const auto lost = std::find(same.begin(), same.end(), "no");
  if (lost == same.end()) {
    EXPECT_NE(r.err.find("kept up to sigma 0.6"), std::string::npos) << r.err;
  } else {
    const auto k = static_cast<std::size_t>(lost - same.begin());
    EXPECT_NE(r.err.find("lost at sigma " + c.at("sigma")[k]), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("becomes " + c.at("mode")[k]), std::string::npos) << r.err;
  }
  EXPECT_NE(r.err.find("C1 seed 1: starting mode circle Z3"), std::string::npos) << r.err;
}

TEST(NoiseRampCli, SeedsDrawDifferentNoiseFromOneSavedState) {
  const auto state = temp("noise_state.json");
  fs::remove(state);
  ASSERT_EQ(run_cli("robot --preset C1 --t-end 20 --save-state " + state.string()).status, 0);
  const std::string ramp = "robot --preset C1 --load-state " + state.string() +
                           " --t-end 30 --noise-ramp 0.05 --hold 40 --format csv --seed ";
  const auto s1 = run_cli(ramp + "1"), s1b = run_cli(ramp + "1"), s2 = run_cli(ramp + "2");
  ASSERT_EQ(s1.status, 0) << s1.err;
  ASSERT_EQ(s2.status, 0) << s2.err;
  EXPECT_EQ(s1.out, s1b.out);
  const auto a = text_columns(s1.out), b = text_columns(s2.out);
  EXPECT_EQ(a.at("mean_speed_m_s")[0], b.at("mean_speed_m_s")[0]);  // level 0: no noise yet
  EXPECT_NE(a.at("mean_speed_m_s")[1], b.at("mean_speed_m_s")[1]);
  fs::remove(state);
}

// The job-array script run without Slurm: its shards, one after another,
// merge into the unsharded table.
TEST(ScanArrayScript, LocalShardsMergeIntoTheUnshardedTable) {
  const auto merged = temp("array.csv"), whole = temp("array_whole.csv");
  const std::string grid =
      "robot-scan --w0 185:195:3 --z0 590:600:2 --settle 4 --measure 8 --ramp-time 2";
  fs::remove(merged);
  fs::remove(whole);
  const std::string cmd = "STSP_BIN='" + std::string(STSP_CLI_PATH) + "' STSP_SCAN='" + grid +
                          "' STSP_OUT='" + merged.string() +
                          "' STSP_LOCAL_SHARDS=2 bash " STSP_SOURCE_DIR
                          "/scripts/scan-array.sbatch 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_EQ(run_cli(grid + " --threads 1 -o " + whole.string()).status, 0);
  EXPECT_EQ(slurp(merged), slurp(whole));
  EXPECT_FALSE(slurp(whole).empty());
  for (int i = 1; i <= 2; ++i) {
    const auto shard = merged.parent_path() /
                       (merged.stem().string() + ".shard-" + std::to_string(i) + "-of-2.csv");
    EXPECT_TRUE(fs::exists(shard));
    fs::remove(shard);
  }
  fs::remove(merged);
  fs::remove(whole);
}

}  // namespace
