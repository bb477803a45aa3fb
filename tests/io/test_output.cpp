// Output files: checked before the work, written through links and devices,
// every write checked, nothing half-written or replaced after a failure or a
// signal, stale temporary files of killed runs cleaned up.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "cli_run.hpp"
#include "scratch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/output_file.hpp"

using namespace stsp;
namespace fs = std::filesystem;
using stsp_test::run_cli;

using stsp_test::TempDir;

using stsp_test::slurp;

namespace {


std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

bool is_char_device(const char* p) {
  struct stat st {};
  return ::lstat(p, &st) == 0 && S_ISCHR(st.st_mode);
}

// The device tests need the system's /dev/null and /dev/full as they come;
// on a machine where something else has replaced one, they cannot tell.
#define REQUIRE_SYSTEM_DEVICES()                                                  \
  if (!is_char_device("/dev/null") || !is_char_device("/dev/full"))               \
  GTEST_SKIP() << "/dev/null or /dev/full is not a character device on this machine"

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// The temporary files of `target` in its directory: .NAME.tmp-XXXXXX.
std::vector<fs::path> temporaries(const fs::path& target) {
  std::vector<fs::path> v;
  std::string prefix = ".";
  prefix += target.filename().string();
  prefix += ".tmp-";
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) == 0 && n.size() == prefix.size() + 6) v.push_back(e.path());
  }
  return v;
}

// Waits until a spawned run has opened its output (a guard against a run
// that never gets there, not a measurement).
bool wait_for_temporary(const fs::path& target) {
  for (int i = 0; i < 6000; ++i) {
    if (!temporaries(target).empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Runs long enough to be interrupted: its output file is opened first.
std::string long_run(const fs::path& out) {
  return "lyapunov --model lorenz --transient 0 --duration 5e5 -o " + out.string();
}

}  // namespace

// ------------------------------------------------------------- the library

TEST(OutputFile, AppearsOnlyOnCommit) {
  TempDir dir("commit");
  const fs::path target = dir / "out.csv";
  {
    OutputFile out(target.string());
    out.stream() << "half";
    EXPECT_EQ(temporaries(target).size(), 1u);
    // destroyed without commit: as if an error had been thrown
  }
  EXPECT_TRUE(dir.names().empty()) << "file or temporary left behind";
  std::ofstream(target) << "old\n";
  {
    OutputFile out(target.string());
    out.stream() << "half";
  }
  EXPECT_EQ(slurp(target), "old\n");  // a failed run never replaces a file
  {
    OutputFile out(target.string());
    out.stream() << "whole\n";
    out.commit();
  }
  EXPECT_EQ(slurp(target), "whole\n");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"out.csv"});
}

TEST(OutputFile, BadTargetsAreRefusedInOneLineBeforeAnyWork) {
  TempDir dir("bad");
  const auto missing = (dir / "no" / "such" / "x.csv").string();
  EXPECT_EQ(refusal([&] { check_output_path(missing); }),
            "cannot write output file '" + missing + "': directory '" +
                (dir / "no" / "such").string() + "' does not exist");
  EXPECT_EQ(refusal([&] { OutputFile f(missing); }), refusal([&] { check_output_path(missing); }));
  EXPECT_EQ(refusal([&] { check_output_path(dir.path.string()); }),
            "cannot write output file '" + dir.path.string() + "': it is a directory");
  std::ofstream(dir / "file") << "x";
  EXPECT_NE(refusal([&] { check_output_path((dir / "file" / "x.csv").string()); })
                .find("Not a directory"),
            std::string::npos);
  if (fs::is_directory("/sys")) {  // unwritable even for root
    EXPECT_NE(refusal([] { check_output_path("/sys/stsp_out.csv"); }).find("Permission denied"),
              std::string::npos);
  }
  EXPECT_EQ(refusal([] { check_output_path(""); }), "(accepted)");
  EXPECT_EQ(refusal([] { check_output_path("-"); }), "(accepted)");
  EXPECT_EQ(refusal([&] { check_output_path((dir / "new.csv").string()); }), "(accepted)");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"file"});  // the check leaves nothing
}

TEST(OutputFile, WritesThroughSymbolicLinks) {
  TempDir dir("link");
  std::ofstream(dir / "real.csv") << "old\n";
  fs::create_symlink("real.csv", dir / "link");
  fs::create_symlink(dir / "link", dir / "link2");  // a chain, absolute
  for (const char* name : {"link", "link2"}) {
    OutputFile out((dir / name).string());
    out.stream() << name << "\n";
    out.commit();
    EXPECT_TRUE(fs::is_symlink(dir / name));
    EXPECT_EQ(slurp(dir / "real.csv"), std::string(name) + "\n");
  }
  fs::create_symlink("made.csv", dir / "dangling");
  OutputFile out((dir / "dangling").string());
  out.stream() << "new\n";
  out.commit();
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
  EXPECT_EQ(slurp(dir / "made.csv"), "new\n");
}

TEST(OutputFile, KeepsThePermissionsOfTheFileItReplaces) {
  TempDir dir("mode");
  const auto target = dir / "out.csv";
  std::ofstream(target) << "old\n";
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  OutputFile out(target.string());
  out.stream() << "new\n";
  out.commit();
  EXPECT_EQ(fs::status(target).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(OutputFile, WritesThroughDevicesAndReportsAFailedWrite) {
  REQUIRE_SYSTEM_DEVICES();
  {
    OutputFile out("/dev/null");
    out.stream() << "nothing\n";
    out.commit();
  }
  EXPECT_TRUE(is_char_device("/dev/null"));
  EXPECT_EQ(refusal([] {
              OutputFile out("/dev/full");
              out.stream() << "x\n";
              out.commit();
            }),
            "writing output file '/dev/full' failed: No space left on device");
  EXPECT_TRUE(is_char_device("/dev/full")) << "/dev/full was replaced";
  TempDir dir("devlink");
  fs::create_symlink("/dev/full", dir / "full");
  EXPECT_NE(refusal([&] {
              OutputFile out((dir / "full").string());
              out.stream() << "x\n";
              out.commit();
            }).find("No space left on device"),
            std::string::npos);
  EXPECT_TRUE(fs::is_symlink(dir / "full"));
  EXPECT_TRUE(is_char_device("/dev/full"));
}

TEST(OutputFile, AppendKeepsWhatIsThereAndWhatWasWritten) {
  TempDir dir("append");
  const auto target = dir / "rows.csv";
  {
    OutputFile out(target.string(), OutputFile::Mode::Append);
    out.stream() << "a\n";
    out.flush();
    EXPECT_EQ(slurp(target), "a\n");  // in place, before any commit
  }
  {
    OutputFile out(target.string(), OutputFile::Mode::Append);
    out.stream() << "b\n";
    out.commit();
  }
  EXPECT_EQ(slurp(target), "a\nb\n");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"rows.csv"});
}

TEST(OutputFile, StaleTemporariesGoLiveOnesStay) {
  TempDir dir("stale");
  const auto target = dir / "out.csv";
  std::ofstream(dir / ".out.csv.tmp-Ab12Cd") << "left by a killed run";
  std::ofstream(dir / ".other.csv.tmp-Ab12Cd") << "another target's";
  std::ofstream(dir / ".out.csv.tmp-long-name") << "not a temporary name";
  {
    OutputFile live(target.string());  // holds its temporary locked
    live.stream() << "live";
    const auto mine = temporaries(target);
    ASSERT_EQ(mine.size(), 1u);  // the stale one is gone
    check_output_path(target.string());
    OutputFile second(target.string());
    EXPECT_TRUE(fs::exists(mine.front())) << "a live temporary was removed";
    second.stream() << "second\n";
    second.commit();
    live.commit();  // the last commit wins
  }
  EXPECT_EQ(slurp(target), "live");
  EXPECT_EQ(dir.names(),
            (std::vector<std::string>{".other.csv.tmp-Ab12Cd", ".out.csv.tmp-long-name", "out.csv"}));
}

// ------------------------------------------------------------- the binary

TEST(OutputCli, BadOutputPathsFailBeforeTheWork) {
  TempDir dir("cli_bad");
  const std::string missing = (dir / "missing" / "x.csv").string();
  // Each of these would compute for seconds to minutes before writing; the
  // one-line refusal comes first (continue, for one, would otherwise print
  // its start orbit on stderr).
  const std::string cases[] = {
      "continue --preset C1 --param z0 --to 700 -o " + missing,
      "continue --preset C1 --param z0 --to 700 -o " + dir.path.string(),
      "orbit --preset C1 --starts 6 -o " + missing,
      "orbit --preset C1 --orbit-file " + missing,
      "equilibria --preset C1 --seeds 2000 -o " + missing,
      "lyapunov --model lorenz --duration 1e4 --running " + missing,
      "robot --preset C1 --t-end 300 --series " + missing,
      "analyse --preset C1 -o " + missing,
      "scan --w0 150:300:4 --z0 0:800:4 --progress never -o " + missing,
      "scan --merge " + (dir / "a.csv").string() + " -o " + missing,
      "simulate --model lorenz --t-end 1000 --dt 0.01 -o " + missing,
  };
  for (const auto& args : cases) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_TRUE(r.err.find("does not exist") != std::string::npos ||
                r.err.find("is a directory") != std::string::npos)
        << args << "\n" << r.err;
  }
  if (fs::is_directory("/sys")) {
    const auto r = run_cli("continue --preset C1 --param z0 --to 700 -o /sys/stsp_out.csv");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("Permission denied"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(dir.names().empty());
}

TEST(OutputCli, StandardOutputOnAFullDeviceIsStatus2) {
  REQUIRE_SYSTEM_DEVICES();
  const char* commands[] = {
      "simulate --preset C1 --t-end 2",
      "analyse --preset C1 --lyapunov-duration 10",
      "orbit --preset C1",
      "equilibria --preset C1 --seeds 20",
      "continue --preset C1 --branch equilibrium --param z0 --to 590",
      "lyapunov --model lorenz --transient 1 --duration 5",
      "robot --preset C1 --t-end 2",
      "scan --w0 190 --z0 600 --progress never",
  };
  for (const char* c : commands) {
    const auto r = run_cli(std::string(c) + " > /dev/full");
    EXPECT_EQ(r.status, 2) << c << "\n" << r.err;
    EXPECT_NE(r.err.find("writing standard output failed: No space left on device"),
              std::string::npos)
        << c << "\n" << r.err;
    EXPECT_EQ(lines(r.err.substr(r.err.find("stsp: error"))), 1) << c << "\n" << r.err;
  }
}

TEST(OutputCli, DevicesAndLinksAreWrittenThrough) {
  REQUIRE_SYSTEM_DEVICES();
  TempDir dir("cli_dev");
  auto r = run_cli("simulate --preset C1 --t-end 1 -o /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_cli("orbit --preset C1 --orbit-file /dev/null --samples 120 -o /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(is_char_device("/dev/null"));
  for (const char* args : {"simulate --preset C1 --t-end 1 -o /dev/full",
                           "robot --preset C1 --t-end 1 --series /dev/full -o /dev/null",
                           "scan --w0 190 --z0 600 --progress never -o /dev/full"}) {
    r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("'/dev/full' failed: No space left on device"), std::string::npos)
        << args << "\n" << r.err;
    EXPECT_TRUE(is_char_device("/dev/full")) << args << " replaced /dev/full";
  }
  std::ofstream(dir / "real.csv") << "old\n";
  fs::create_symlink("real.csv", dir / "link");
  r = run_cli("simulate --preset C1 --t-end 1 --format csv -o " + (dir / "link").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_EQ(slurp(dir / "real.csv").rfind("t,", 0), 0u);
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"link", "real.csv"}));
}

TEST(OutputCli, AFailedRunNeverReplacesAFile) {
  TempDir dir("cli_fail");
  const auto out = dir / "out.csv";
  const std::pair<std::string, int> cases[] = {
      // CVODE stops with CV_TOO_MUCH_WORK after the output was opened.
      {"simulate --preset C1 --t-end 10 --dt 1 --max-step 1e-3 --max-steps 100", 3},
      // The branch stops after its first point (steps below the smallest).
      {"continue --preset C1 --branch equilibrium --param z0 --to 0 --ds 1e-12 --ds-max 10", 3},
      {"robot --preset C1 --environment air --gravity -9.81 --world-limit 20 --t-end 10 "
       "--series " + (dir / "series.csv").string(), 3},
  };
  for (const auto& [args, status] : cases) {
    std::ofstream(out) << "old\n";
    const auto r = run_cli(args + " -o " + out.string());
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_EQ(slurp(out), "old\n") << args;
    EXPECT_EQ(dir.names(), std::vector<std::string>{"out.csv"}) << args;
  }
}

TEST(OutputCli, SigintAndSigtermRemoveTheTemporaryFile) {
  for (int sig : {SIGINT, SIGTERM}) {
    TempDir dir("cli_sig");
    const auto out = dir / "out.csv";
    std::ofstream(out) << "old\n";
    const pid_t pid = stsp_test::spawn_cli(long_run(out));
    ASSERT_TRUE(wait_for_temporary(out));
    ::kill(pid, sig);
    const int st = stsp_test::wait_cli(pid);
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "status " << st;  // the signal's own end
    EXPECT_EQ(dir.names(), std::vector<std::string>{"out.csv"}) << strsignal(sig);
    EXPECT_EQ(slurp(out), "old\n");
  }
}

TEST(OutputCli, TheNextRunRemovesWhatASigkillLeftButNotALiveRunsFile) {
  TempDir dir("cli_kill");
  const auto out = dir / "out.csv";
  const pid_t killed = stsp_test::spawn_cli(long_run(out));
  ASSERT_TRUE(wait_for_temporary(out));
  ::kill(killed, SIGKILL);
  stsp_test::wait_cli(killed);
  const auto stale = temporaries(out);
  ASSERT_EQ(stale.size(), 1u);  // nothing can clean up after SIGKILL itself
  const pid_t live = stsp_test::spawn_cli(long_run(out));
  for (int i = 0; i < 6000 && (fs::exists(stale.front()) || temporaries(out).size() != 1); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(fs::exists(stale.front())) << "the stale temporary survived the next run";
  ASSERT_EQ(temporaries(out).size(), 1u);
  const auto live_temp = temporaries(out).front();
  const auto r = run_cli("simulate --preset C1 --t-end 1 --format csv -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(live_temp)) << "a live run's temporary was removed";
  ::kill(live, SIGTERM);
  stsp_test::wait_cli(live);
  EXPECT_EQ(dir.names(), std::vector<std::string>{"out.csv"});
  EXPECT_EQ(slurp(out).rfind("t,", 0), 0u);
}
