// End-to-end checks of the `stsp` binary: what a user sees.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <numbers>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <algorithm>
#include <unistd.h>

#include "cli_run.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/version.hpp"
#include "stsp/io/csv.hpp"

namespace fs = std::filesystem;

namespace {

using stsp_test::CliRun;
CliRun run(const std::string& args) { return stsp_test::run_cli(args); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// CSV output as columns by name, every cell as text.
std::map<std::string, std::vector<std::string>> text_columns(const std::string& csv) {
  const auto table = stsp::CsvTable::parse(csv, "stdout");
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& name : table.columns()) out[name];
  for (const auto& row : table.rows())
    for (std::size_t i = 0; i < row.size(); ++i) out[table.columns()[i]].push_back(row.text(i));
  return out;
}

// The same as numbers; text cells (names, status) and empty cells become NaN.
std::map<std::string, std::vector<double>> columns(const std::string& csv) {
  const auto table = stsp::CsvTable::parse(csv, "stdout");
  std::map<std::string, std::vector<double>> out;
  for (const auto& name : table.columns()) out[name];
  for (const auto& row : table.rows())
    for (std::size_t i = 0; i < row.size(); ++i) {
      double v = NAN;
      try {
        v = row.any_number(i);
      } catch (const stsp::InputError&) {
      }
      out[table.columns()[i]].push_back(v);
    }
  return out;
}

}  // namespace

TEST(Cli, BadInputGivesOneLineAndNonZeroStatus) {
  const char* cases[] = {
      "simulate --no-such-flag",                 // unknown flag
      "simulate --w0 abc",                       // not a number
      "simulate --w0 nan",                       // NaN
      "simulate --umax 0.5",                     // out of range
      "simulate --set tu=0",                     // out of range
      "simulate --preset C9",                    // unknown preset
      "simulate --preset all",                   // one set only
      "simulate --model nope",                   // unknown model
      "simulate --x0 1,2",                       // wrong state size
      "simulate --dt -1",                        // bad grid
      "simulate --rtol 2",                       // bad tolerance
      "simulate --integrator euler",             // unknown integrator
      "simulate --format xml",                   // unknown format
      "simulate --output /no/such/dir/out.csv",  // unwritable output
      "frobnicate",                              // unknown subcommand
  };
  for (const char* c : cases) {
    const CliRun r = run(c);
    EXPECT_EQ(r.status, 2) << c << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << c << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c;
  }
  EXPECT_NE(run("simulate --w0 nan").err.find("w0 = nan"), std::string::npos);
  EXPECT_NE(run("simulate --preset C9").err.find("'C9'"), std::string::npos);
}

TEST(Cli, IntegratorFailureLeavesNoFileBehind) {
  const fs::path dir = fs::temp_directory_path() / "stsp_cli_fail";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "series.csv";
  // 100 steps of at most 1 ms cannot cover 1 s: CVODE stops with
  // CV_TOO_MUCH_WORK after the output file was opened.
  const CliRun r = run("simulate --preset C1 --t-end 10 --dt 1 --max-step 1e-3 --max-steps 100 "
                       "--output " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir)) << "partial output left behind";
  fs::remove_all(dir);
}

TEST(Cli, HelpListsOptionsWithDefaults) {
  const CliRun r = run("simulate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"--t-end", "[s]", "--rtol", "--preset", "--static-synapses", "--format"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(Cli, C1ShowsSequentialActivationAndStaticSynapsesSettle) {
  const CliRun r = run("simulate --preset C1 --t-end 60 --dt 0.01 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  auto c = columns(r.out);
  const auto& t = c["t"];
  ASSERT_NEAR(t.back(), 60.0, 1e-12);
  // Over the last 20 s every neuron takes its turn: each one's firing rate
  // comes close to 1 while the others are near 0, and the turns repeat.
  for (const char* y : {"y1", "y2", "y3"}) {
    int high_episodes = 0;
    bool high = false;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < 40) continue;
      const bool now = c[y][k] > 0.9;
      if (now && !high) ++high_episodes;
      high = now;
    }
    EXPECT_GE(high_episodes, 3) << y;
  }
  const CliRun s = run("simulate --preset C1 --t-end 60 --dt 0.01 --format csv --static-synapses");
  ASSERT_EQ(s.status, 0) << s.err;
  auto cs = columns(s.out);
  for (const char* x : {"x1", "x2", "x3"}) {
    const auto& v = cs[x];
    const auto [lo, hi] = std::minmax_element(v.end() - 1000, v.end());
    EXPECT_LT(*hi - *lo, 1e-6) << x << " still moves with static synapses";
  }
}

TEST(Cli, JsonAndOtherModelsAndNetworkSizes) {
  const CliRun j = run("simulate --model van-der-pol --set mu=2 --t-end 1 --dt 0.5 --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  // A metadata block (toolkit version, command line, parameters), then the rows.
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["metadata"]["toolkit"], "stsp");
  EXPECT_EQ(doc["metadata"]["version"], stsp::version());
  EXPECT_EQ(doc["metadata"]["command"],
            "stsp simulate --model van-der-pol --set mu=2 --t-end 1 --dt 0.5 --format json");
  EXPECT_EQ(doc["metadata"]["parameters"]["van-der-pol"]["mu"], 2.0);
  ASSERT_EQ(doc["rows"].size(), 3u);  // t = 0, 0.5, 1
  EXPECT_EQ(doc["rows"][2]["t"], 1.0);
  EXPECT_TRUE(doc["rows"][0].contains("x") && doc["rows"][0].contains("v"));
  const CliRun five = run("simulate --neurons 5 --t-end 2 --dt 1 --format csv");
  ASSERT_EQ(five.status, 0) << five.err;
  EXPECT_NE(five.out.find("phi5"), std::string::npos);
  EXPECT_NE(five.out.find("xt5"), std::string::npos);
  const CliRun two = run("simulate --neurons 2 --t-end 2 --dt 1 --format csv --integrator dopri5");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(run("simulate --model lorenz --w0 3").status, 2);
  EXPECT_EQ(run("simulate --model lorenz --set nope=3").status, 2);
}

// `stsp robot`.
// The main job's table: one row per set, with the simulation, orbit and
// Lyapunov columns telling one consistent story for C1 and S2.
TEST(Cli, AnalyseRowsAgreeAcrossMethods) {
  const CliRun r = run("analyse --preset C1,S2 --lyapunov-duration 100 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(lines(r.out), 3);
  auto c = columns(r.out);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    // The period from crossings of a sampled run against the shooting period.
    EXPECT_NEAR(c["sim_period_s"][k], c["period_s"][k], 1e-5 * c["period_s"][k]);
    EXPECT_LT(c["mu_trivial_err"][k], 1e-6);
    EXPECT_LT(c["mu_lead_abs"][k], 1.0);
    // A stable cycle has its leading Lyapunov exponent at zero.
    EXPECT_LT(std::abs(c["lambda1"][k]), 5 * c["lambda1_se"][k] + 0.01);
    EXPECT_LT(c["static_x1_range"][k], 1e-6);  // static synapses: at rest
  }
  EXPECT_NEAR(c["period_s"][0], 4.603166, 1e-5);  // C1, as stsp orbit gives it
  const auto t = text_columns(r.out);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(t.at("kind")[k], "cycle");
    EXPECT_EQ(t.at("stability")[k], "stable");
    EXPECT_EQ(t.at("symmetry")[k], "rotating wave Z3");
    EXPECT_EQ(t.at("verdict")[k], "limit cycle");
    EXPECT_EQ(t.at("peak_order")[k], "1-3-2");
    // The robot beside the isolated network: suspended in air it keeps the
    // isolated cycle's waveform with a period a few per cent longer.
    EXPECT_EQ(t.at("robot_status")[k], "ok");
    EXPECT_GT(c["air_waveform_correlation"][k], 0.99);
    EXPECT_NEAR(c["air_period_ratio"][k], 1.035, 0.03);
  }
  // On the ground from the default start: C1 circles, S2 snakes.
  EXPECT_EQ(t.at("mode")[0], "circle");
  EXPECT_EQ(t.at("weight_symmetry")[0], "Z3");
  EXPECT_NEAR(c["mode_period_ratio"][0], 4.7712 / 4.60317, 1e-3);
  EXPECT_EQ(t.at("mode")[1], "snake");
  EXPECT_EQ(t.at("weight_symmetry")[1], "2+1");
}

TEST(CliRobot, SummaryRowAndSeries) {
  const fs::path dir = fs::temp_directory_path() / ("stsp_cli_robot_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto series = dir / "series.csv";
  const auto r = run("robot --preset C1 --t-end 4 --sample 0.02 --format csv --series " +
                     series.string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto summary = columns(r.out);
  ASSERT_EQ(lines(r.out), 2);
  EXPECT_GT(summary["distance_m"][0], 0.5);
  std::ifstream in(series);
  std::stringstream ss;
  ss << in.rdbuf();
  auto s = columns(ss.str());
  ASSERT_EQ(s["t"].size(), 201u);  // 0, 0.02, ..., 4
  EXPECT_DOUBLE_EQ(s["t"].back(), 4.0);
  EXPECT_EQ(s.count("xa3") + s.count("phi3") + s.count("qw"), 3u);
  // Same inputs, same bytes.
  const auto again = run("robot --preset C1 --t-end 4 --sample 0.02 --format csv");
  EXPECT_EQ(again.out, r.out);
  fs::remove_all(dir);
}

TEST(CliRobot, AllPresetsGiveOneRowEach) {
  const auto r = run("robot --preset all --t-end 2 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out), 10);
}

TEST(CliRobot, BadInputAndBlowUp) {
  const fs::path dir = fs::temp_directory_path() / ("stsp_cli_robot_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto map = dir / "bad.txt";
  std::ofstream(map) << "####\n#R.#\n#.?#\n####\n";
  const std::pair<std::string, std::string> cases[] = {
      {"robot --preset C1 --dt 0", "dt"},
      {"robot --preset C1 --sample 0.0015", "whole multiple"},
      {"robot --preset C1 --environment moon", "moon"},
      {"robot --preset C1 --environment maze --map " + map.string(), "line 3, column 3"},
      {"robot --preset C1 --neurons 4", "three rods"},
      {"robot --preset C1 --actuator motor", "motor"},
      {"robot --preset C1 --series -", "both go to stdout"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  // A free fall without ground leaves the world: status 3 and its time, no file.
  const auto out = dir / "fall.csv";
  const auto r = run("robot --preset C1 --environment air --gravity -9.81 --world-limit 20 "
                     "--t-end 10 --series " + out.string() + " -o " + (dir / "s.csv").string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("left the world"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("t = 2.0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // With several presets the failure is a row, the other rows still come, and
  // the status says that a run failed.
  const auto all = run("robot --preset C1,S2 --environment air --gravity -9.81 --world-limit 20 "
                       "--t-end 3 --format csv");
  EXPECT_EQ(all.status, 3) << all.err;
  EXPECT_NE(all.err.find("2 of 2 runs failed"), std::string::npos) << all.err;
  EXPECT_EQ(lines(all.out), 3);
  EXPECT_NE(all.out.find("failed: robot 1 left the world"), std::string::npos) << all.out;
  fs::remove_all(dir);
}

TEST(CliRobot, CompareIsolatedAirGround) {
  const auto r = run("robot --preset C1 --compare --t-end 40 --transient 20 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  auto c = columns(r.out);
  ASSERT_EQ(c["period_s"].size(), 3u);
  // The isolated cycle and the suspended robot's weights share their period
  // to within a few per cent and their waveforms closely.
  EXPECT_NEAR(c["period_ratio"][1], 1.0, 0.05);
  EXPECT_GT(c["waveform_correlation"][1], 0.9);
  // Two methods for the isolated period: crossings of the sampled run and
  // shooting, whose trivial Floquet multiplier checks it.
  EXPECT_NEAR(c["shooting_period_s"][0], c["period_s"][0], 1e-4 * c["period_s"][0]);
  EXPECT_LT(c["trivial_multiplier_distance"][0], 1e-6);
}

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

}  // namespace

// A run of 2T and a run of T, saved, loaded and run for T more end in the
// same state file, byte for byte (chaos and sensor noise: any lost bit shows).
TEST(CliRobot, SavedAndLoadedRunEqualsOneRun) {
  const TempDir d("stsp_cli_state");
  const std::string common = "robot --preset chaos-U1b --noise 0.02 --format csv -o " + (d / "s.csv");
  ASSERT_EQ(run(common + " --t-end 6 --save-state " + (d / "straight.json")).status, 0);
  ASSERT_EQ(run(common + " --t-end 3 --save-state " + (d / "half.json")).status, 0);
  const auto r = run(common + " --load-state " + (d / "half.json") + " --t-end 3 --save-state " +
                     (d / "resumed.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string a = read_file(d / "straight.json"), b = read_file(d / "resumed.json");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  // The loaded run's window starts at the loaded time.
  EXPECT_NE(read_file(d / "s.csv").find(",ok,2.7,"), std::string::npos) << read_file(d / "s.csv");
}

TEST(CliRobot, StateFilesOfAnotherWorldOrVersionAreRefused) {
  const TempDir d("stsp_cli_state_bad");
  ASSERT_EQ(run("robot --preset C1 --t-end 1 -o " + (d / "a.csv") + " --save-state " +
                (d / "s.json"))
                .status,
            0);
  std::string text = read_file(d / "s.json");
  auto write = [&](const std::string& name, std::string from, std::string to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    std::ofstream(d / name) << t;
    return d / name;
  };
  const std::pair<std::string, std::string> cases[] = {
      {"robot --preset C1 --robots 2 --load-state " + (d / "s.json"),
       "another world: world.robots is 1 there, 2 here"},
      {"robot --preset C1 --environment air --load-state " + (d / "s.json"), "world.ground"},
      {"robot --preset C1 --dt 0.0005 --load-state " + (d / "s.json"), "world.dt_s"},
      {"robot --preset C1 --load-state " + write("v.json", "\"version\": 1", "\"version\": 7"),
       "version: is 7"},
      {"robot --preset C1 --load-state " + write("f.json", "\"path_m\"", "\"path_mm\""),
       "robots[0].path_m: is missing"},
      {"robot --preset C1 --load-state " + write("t.json", "\"steps\": 1000", "\"steps\": \"1000\""),
       "steps: is not an integer"},
      {"robot --preset C1 --load-state " + (d / "none.json"), "cannot read state file"},
      {"robot --preset C1,S2 --load-state " + (d / "s.json"), "single preset"},
      {"robot --preset C1 --quick-step 20 --save-state " + (d / "q.json"), "--quick-step"},
      {"robot --preset C1 --x0 0,0,0,1,1,1,0.5,0.5", "has 8 values, not 9"},
      {"robot --preset C1 --x0 0,0,0,1,1,0.5,0.5,0.5,0.5", "initial u3 = 0.5 lies outside"},
      {"robot --preset C1 --robots 3 --heading 0,1", "given 2 times for 3 robots"},
      {"robot --preset C1 --velocity 1,2", "has 2 values, not 3"},
      {"robot --preset C1 --robots 40 --environment arena", "do not fit into a 6 x 6 m arena"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = run(args + " -o " + (d / "out.csv"));
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "out.csv")) << args;
    EXPECT_FALSE(fs::exists(d / "q.json")) << args;
  }
}

TEST(CliRobot, StartsPerRobotAndSeveralRobotsInTheArena) {
  const auto r = run("robot --preset C1 --robots 3 --environment arena --t-end 4 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out), 4);
  // Per-robot starts: a robot turned by a quarter turn and one pushed.
  const auto s = run("robot --preset C1 --robots 2 --t-end 4 --format csv --heading 0,1.5707963 "
                     "--velocity 0,0,0 --velocity 0.5,0,0");
  ASSERT_EQ(s.status, 0) << s.err;
  auto c = columns(s.out);
  ASSERT_EQ(c["distance_m"].size(), 2u);
  EXPECT_NE(c["distance_m"][0], c["distance_m"][1]);
  // Each row's kinetic energy is its own robot's.
  EXPECT_NE(c["max_kinetic_energy_J"][0], c["max_kinetic_energy_J"][1]);
}

// The summary names the mode; --lyapunov adds the closed loop's exponent.
TEST(CliRobot, ModeAndLyapunovColumns) {
  const auto r = run("robot --preset C1 --static-synapses --t-end 50 --transient 25 --lyapunov "
                     "--format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = text_columns(r.out);
  EXPECT_EQ(t.at("mode")[0], "rest");
  EXPECT_EQ(t.at("lyap_reduction")[0], "plane+yaw");
  auto c = columns(r.out);
  EXPECT_LT(c["lyap_max"][0] + 3 * c["lyap_max_se"][0], 0.0);
  // The rule goes to stderr, the table is untouched by it.
  EXPECT_NE(r.err.find("mode rule"), std::string::npos);
  const TempDir d("stsp_cli_lyap_bad");
  const std::pair<std::string, std::string> cases[] = {
      {"robot --preset C1 --lyapunov --lyapunov-interval 0.0015", "whole multiple"},
      {"robot --preset C1 --lyapunov --lyapunov-d0 0", "d0 = 0"},
      {"robot --preset C1 --lyapunov --quick-step 20", "direct solver"},
  };
  for (const auto& [args, needle] : cases) {
    const auto b = run(args + " -o " + (d / "out.csv"));
    EXPECT_EQ(b.status, 2) << args;
    EXPECT_NE(b.err.find(needle), std::string::npos) << args << ": " << b.err;
    EXPECT_EQ(lines(b.err), 1) << b.err;
    EXPECT_FALSE(fs::exists(d / "out.csv"));
  }
}

// --ramp-from reaches S1's snake, --starts lists distinct modes with a start
// that reproduces each; bad ramps and combinations are one line, status 2.
TEST(CliRobot, RampsAndStarts) {
  const auto r = run("robot --preset S1 --ramp-from 240,380 --ramp-time 100 --t-end 250 "
                     "--format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = text_columns(r.out);
  EXPECT_EQ(t.at("mode")[0], "snake");
  EXPECT_EQ(t.at("weight_symmetry")[0], "2+1");
  EXPECT_EQ(t.at("window_s")[0], "135");  // after the ramp, a tenth of the rest
  const auto s = run("robot --preset C1 --starts 3 --seed 2 --t-end 40 --format csv");
  ASSERT_EQ(s.status, 0) << s.err;
  const auto st = text_columns(s.out);
  ASSERT_FALSE(st.at("reached").empty());
  // One cell (its commas quoted in the CSV): the whole network state.
  const auto& x0 = st.at("start_x0")[0];
  EXPECT_EQ(std::count(x0.begin(), x0.end(), ','), 8) << x0;
  const TempDir d("stsp_cli_ramp_bad");
  const std::pair<std::string, std::string> cases[] = {
      {"robot --preset S1 --ramp-from 240,380 --ramp-time -5", "--ramp-time -5 s must be > 0"},
      {"robot --preset S1 --ramp-from 240,380", "go together"},
      {"robot --preset S1 --ramp-from 240 --ramp-time 5", "has 1 values, not 2"},
      {"robot --preset S1 --ramp-from 240,380 --ramp-time 700", "shorter than --t-end"},
      {"robot --preset S1 --ramp-from 240,380 --ramp-time 100 --transient 50", "inside the ramp"},
      {"robot --preset S1 --starts 2 --series " + (d / "s.csv"), "--starts runs many worlds"},
      {"robot --preset S1 --starts 2 --threads 0", "--threads 0"},
      {"robot --preset S1 --starts -1", "--starts -1"},
  };
  for (const auto& [args, needle] : cases) {
    const auto b = run(args + " -o " + (d / "out.csv"));
    EXPECT_EQ(b.status, 2) << args;
    EXPECT_NE(b.err.find(needle), std::string::npos) << args << ": " << b.err;
    EXPECT_EQ(lines(b.err), 1) << b.err;
    EXPECT_FALSE(fs::exists(d / "out.csv"));
  }
}

// docs/columns.md is the vocabulary as `stsp columns --format md` prints it;
// every column a command writes is checked against the vocabulary when it is
// set (report::Record), so the table documents every output there is.
TEST(Cli, ColumnVocabularyDocumentIsCurrent) {
  const CliRun r = run("columns --format md");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(std::string(STSP_SOURCE_DIR) + "/docs/columns.md");
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_EQ(doc.str(), r.out) << "regenerate: stsp columns --format md > docs/columns.md";
  EXPECT_NE(r.out.find("| `mu_trivial_err` |"), std::string::npos);
}

// The scan's row file is CSV; --format table or json renders the same rows.
TEST(Cli, ScanRendersItsRowsAsJsonAndTable) {
  const std::string grid = "scan --w0 150:300:2 --z0 300:400:2 --lyapunov-duration 0 --threads 1";
  const CliRun csv = run(grid);
  const CliRun json = run(grid + " --format json");
  const CliRun table = run(grid + " --format table");
  ASSERT_EQ(csv.status, 0) << csv.err;
  ASSERT_EQ(json.status, 0) << json.err;
  ASSERT_EQ(table.status, 0) << table.err;
  const auto rows = nlohmann::json::parse(json.out)["rows"];
  const auto t = stsp::CsvTable::parse(csv.out, "scan");
  ASSERT_EQ(rows.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(rows[i]["kind"], t[i].text("kind"));
    EXPECT_EQ(rows[i]["z0"].get<double>(), t[i].number("z0"));
  }
  EXPECT_EQ(lines(table.out), 1 + static_cast<int>(t.size()));
  EXPECT_EQ(run(grid + " --format json --shard 1/2").status, 2);
}

// --from-hopf starts the cycle branch at the symmetric state's double Hopf
// point (the rotating wave, period 2 pi / omega there) and follows it up to
// C1's z0; --switch follows the branch crossing at a branch point.
TEST(CliContinue, FromHopfAndBranchSwitching) {
  const std::string sym = "-5.066563922,-5.066563922,-5.066563922,1,1,1,0.883564371,0.883564371,"
                          "0.883564371";
  const auto h = run("continue --preset C1 --param z0 --to 600 --from-hopf 1 --hopf-to 0 --x0 " +
                     sym + " --special-only --format csv");
  ASSERT_EQ(h.status, 0) << h.err;
  const auto t = text_columns(h.out);
  ASSERT_GE(t.at("type").size(), 2u);
  EXPECT_EQ(t.at("type").front(), "EP");
  EXPECT_NEAR(std::stod(t.at("z0").front()), 214.2650411, 1e-6);
  EXPECT_NEAR(std::stod(t.at("period_s").front()), 2 * std::numbers::pi / 4.274169078, 1e-6);
  EXPECT_EQ(t.at("type").back(), "EP");
  EXPECT_EQ(t.at("z0").back(), "600");
  EXPECT_EQ(t.at("stability").back(), "stable");  // C1's rotating wave
  const auto b = run("continue --preset C1 --branch equilibrium --param z0 --to 0 --x0 " + sym +
                     " --switch 1 --format csv");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("switching at the BP at z0 = 191.15687"), std::string::npos) << b.err;
  const auto bt = text_columns(b.out);
  // The crossing branch leaves the symmetric subspace: x1 differs from x2.
  const auto& x1 = bt.at("x1");
  const auto& x2 = bt.at("x2");
  ASSERT_GE(x1.size(), 3u);
  EXPECT_GT(std::abs(std::stod(x1.back()) - std::stod(x2.back())), 1e-3);
}

// `stsp curve` follows the Hopf point of C1's stable one-winner focus in
// w0: the first row is the one-parameter branch's Hopf point, the last the
// target, and a curve of the symmetric state's double Hopf point is refused.
TEST(CliCurve, HopfCurveOfTheFocusInW0) {
  const auto r = run("curve --preset C1 --type H --start z0 --vary w0 --to 230 --at 210 "
                     "--special-only --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("starting from the H at z0 = 585.2159"), std::string::npos) << r.err;
  const auto t = text_columns(r.out);
  ASSERT_GE(t.at("type").size(), 3u);
  EXPECT_EQ(t.at("type").front(), "EP");
  EXPECT_NEAR(std::stod(t.at("z0").front()), 585.216, 1e-3);
  EXPECT_EQ(t.at("w0").front(), "190");
  EXPECT_EQ(t.at("type").back(), "EP");
  EXPECT_EQ(t.at("w0").back(), "230");
  EXPECT_NE(std::find(t.at("type").begin(), t.at("type").end(), "UZ"), t.at("type").end());
  for (const auto& v : t.at("critical_re")) EXPECT_LT(std::abs(std::stod(v)), 1e-8);
  const std::string sym = "-5.066563922,-5.066563922,-5.066563922,1,1,1,0.883564371,0.883564371,"
                          "0.883564371";
  const auto d = run("curve --preset C1 --type H --start z0 --vary w0 --to 250 --x0 " + sym);
  EXPECT_EQ(d.status, 2) << d.err;
  EXPECT_NE(d.err.find("pairs on the imaginary axis at once"), std::string::npos) << d.err;
  EXPECT_EQ(lines(d.err), 2) << d.err;  // the start announcement and the refusal
}

// On the Bogdanov-Takens normal form the Hopf curve runs through the BT
// point into neutral saddles, and the fold curve of the same branch meets it
// at the same place: both BT rows at (beta1, beta2) = (0, 0) to 1e-7, the
// H row's check kappa within its tolerance, the rows past it neutral saddles
// without a frequency.
TEST(CliCurve, HopfCurveOfTheBogdanovTakensNormalFormPassesBT) {
  const auto h = run("curve --model bogdanov-takens --type H --start beta1 --vary beta2 --to -1 "
                     "--format csv --precision 17");
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.err.find("BT at (beta1, beta2)"), std::string::npos) << h.err;
  EXPECT_NE(h.err.find("are neutral saddles"), std::string::npos) << h.err;
  const auto t = text_columns(h.out);
  const auto& type = t.at("type");
  const auto it = std::find(type.begin(), type.end(), "BT");
  ASSERT_NE(it, type.end());
  const auto k = static_cast<std::size_t>(it - type.begin());
  EXPECT_EQ(t.at("check")[k], "kappa");
  EXPECT_EQ(t.at("h_kind")[k], "bogdanov_takens");
  EXPECT_LE(std::stod(t.at("distance")[k]), std::stod(t.at("tolerance")[k]));
  const double hb1 = std::stod(t.at("beta1")[k]), hb2 = std::stod(t.at("beta2")[k]);
  EXPECT_NEAR(hb1, 0.0, 1e-7);
  EXPECT_NEAR(hb2, 0.0, 1e-7);
  EXPECT_EQ(t.at("h_kind").front(), "hopf");
  EXPECT_EQ(t.at("h_kind").back(), "neutral_saddle");
  EXPECT_EQ(t.at("hopf_omega").back(), "");
  EXPECT_NEAR(std::stod(t.at("kappa").back()), -2.0, 1e-8);  // kappa = 2 beta2 at beta2 = -1
  const auto l = run("curve --model bogdanov-takens --type LP --start beta1 --start-to 1 "
                     "--vary beta2 --to -1 --special-only --format csv --precision 17");
  ASSERT_EQ(l.status, 0) << l.err;
  const auto lt = text_columns(l.out);
  const auto lk = std::find(lt.at("type").begin(), lt.at("type").end(), "BT");
  ASSERT_NE(lk, lt.at("type").end()) << l.err;
  const auto j = static_cast<std::size_t>(lk - lt.at("type").begin());
  EXPECT_NEAR(std::stod(lt.at("beta1")[j]), hb1, 1e-7);
  EXPECT_NEAR(std::stod(lt.at("beta2")[j]), hb2, 1e-7);
}

// `stsp curve --type PD` starts from the first period doubling of the cycle
// branch of C1's rotating wave in z0 and follows it in w0: the first row is
// the branch's PD, the last the target, every row within the bound printed
// with it; JSON carries the same rows.
TEST(CliCurve, PeriodDoublingCurveOfTheRotatingWaveInW0) {
  const std::string cmd =
      "curve --preset C1 --type PD --start z0 --start-to 150 --vary w0 --to 192 --at 191";
  const auto r = run(cmd + " --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("starting from the PD at z0 = 196.94596"), std::string::npos) << r.err;
  const auto t = text_columns(r.out);
  ASSERT_GE(t.at("type").size(), 3u);
  EXPECT_EQ(t.at("type").front(), "EP");
  EXPECT_NEAR(std::stod(t.at("z0").front()), 196.945967, 1e-5);
  EXPECT_EQ(t.at("w0").front(), "190");
  EXPECT_EQ(t.at("type").back(), "EP");
  EXPECT_EQ(t.at("w0").back(), "192");
  EXPECT_NE(std::find(t.at("type").begin(), t.at("type").end(), "UZ"), t.at("type").end());
  for (std::size_t i = 0; i < t.at("distance").size(); ++i)
    EXPECT_LE(std::stod(t.at("distance")[i]), std::stod(t.at("tolerance")[i])) << i;
  const auto j = run(cmd + " --special-only --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto rows = nlohmann::json::parse(j.out)["rows"];
  ASSERT_EQ(rows.size(), 3u);  // EP, UZ, EP
  EXPECT_EQ(rows[1]["type"], "UZ");
  EXPECT_EQ(rows[1]["w0"].get<double>(), 191.0);
  EXPECT_TRUE(rows[1].contains("period_s") && rows[1].contains("test_g"));
}

// The PD curve through the z0 branch's second period doubling meets a
// fold-flip and a 1:2 resonance: with --special-only they are rows of their
// own between the ends, each with the quantity that vanishes and its bound,
// in JSON and in CSV alike; the summary names them.
TEST(CliCurve, CodimensionTwoPointsOfAPeriodDoublingCurveAreRowsOfTheirOwn) {
  const std::string cmd =
      "curve --preset C1 --type PD --index 2 --start z0 --start-to 150 --vary w0 --to 170 "
      "--max-points 30 --special-only";
  const auto j = run(cmd + " --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto rows = nlohmann::json::parse(j.out)["rows"];
  ASSERT_EQ(rows.size(), 3u) << j.out;  // EP, LPPD, R2 (the curve stops at --max-points)
  EXPECT_EQ(rows[0]["type"], "EP");
  EXPECT_EQ(rows[1]["type"], "LPPD");
  EXPECT_EQ(rows[2]["type"], "R2");
  EXPECT_NEAR(rows[1]["w0"].get<double>(), 186.4552974, 1e-6);
  EXPECT_NEAR(rows[2]["w0"].get<double>(), 183.0278673, 1e-6);
  EXPECT_EQ(rows[1]["check"], "mu - 1");
  EXPECT_EQ(rows[2]["check"], "mu + 1");
  for (std::size_t k = 1; k < 3; ++k)
    EXPECT_LE(rows[k]["check_distance"].get<double>(), rows[k]["check_tolerance"].get<double>());
  EXPECT_NE(j.err.find("LPPD at (z0, w0) = (184.7797"), std::string::npos) << j.err;
  const auto c = run(cmd + " --format csv");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto t = text_columns(c.out);
  ASSERT_EQ(t.at("type").size(), 3u);
  EXPECT_EQ(t.at("type")[1], "LPPD");
  EXPECT_EQ(t.at("check")[2], "mu + 1");
  EXPECT_EQ(t.at("check")[0], "");
}
