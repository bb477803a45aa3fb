// SIGINT and SIGTERM during the long commands: the process ends of the signal
// (a shell shows status 130 or 143), promptly, no temporary file is left, an
// existing output is untouched, and a scan file keeps exactly its complete
// rows, which --resume completes into the file of an uninterrupted run. The
// tests wait for a file or a line to appear (a guard against a run that never
// gets there), never for a time.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

using stsp_test::TempDir;

using stsp_test::slurp;

namespace {


// Starts the binary with stderr into `err` (stdout discarded).
pid_t spawn(const std::string& args, const fs::path& err) {
  const std::string cmd =
      "exec " + std::string(STSP_CLI_PATH) + " " + args + " >/dev/null 2>" + err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(sig, SIG_DFL);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Polls until `ready` holds or the child has ended (a guard, not a timing).
bool wait_until(pid_t pid, const std::function<bool()>& ready) {
  for (int i = 0; i < 30000; ++i) {
    if (ready()) return true;
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

bool has_temporary(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

long count_lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

void expect_died_of(int st, int sig, const std::string& what) {
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig)
      << what << ": wait status " << st << ", expected death by " << strsignal(sig);
}

}  // namespace

namespace {

// `grid` ends in "-o ": killed by each signal after its first row, the file
// keeps a prefix of whole rows of the uninterrupted run, which --resume
// completes into that run's file.
void expect_kept_rows_resume(const std::string& name, const std::string& grid) {
  TempDir dir(name);
  const auto plain = dir / "plain.csv";
  const auto r = stsp_test::run_cli(grid + plain.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string full = slurp(plain);
  for (int sig : {SIGINT, SIGTERM}) {
    const auto out = dir / ("cut" + std::to_string(sig) + ".csv");
    const pid_t pid = spawn(grid + out.string(), dir / "err.txt");
    // The header and its column line, then at least one row.
    ASSERT_TRUE(wait_until(pid, [&] { return count_lines(slurp(out)) >= 3; }))
        << name << " ended before it could be interrupted";
    ::kill(pid, sig);
    expect_died_of(stsp_test::wait_cli(pid), sig, name);
    const std::string cut = slurp(out);
    ASSERT_FALSE(cut.empty());
    EXPECT_EQ(cut.back(), '\n') << name << ": the file ends in half a row";
    EXPECT_EQ(full.compare(0, cut.size(), cut), 0)
        << name << ": the kept rows are not a prefix of the scan";
    EXPECT_LT(cut.size(), full.size()) << name << " had finished: nothing was interrupted";
    const auto resumed = stsp_test::run_cli(grid + out.string() + " --resume");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(slurp(out), full) << name << ": resumed file";
  }
}

}  // namespace

TEST(Signals, ScanKeepsItsCompleteRowsAndResumesToTheUninterruptedFile) {
  expect_kept_rows_resume(
      "scan", "scan --w0 170:230:6 --z0 450:650:8 --progress never --threads 1 -o ");
}

// The robot's scan on the same engine, each point a run continued from its
// neighbour's state (about a quarter of a second each, eight of them).
TEST(Signals, RobotScanKeepsItsCompleteRowsAndResumesToTheUninterruptedFile) {
  expect_kept_rows_resume("robot-scan",
                          "robot-scan --w0 185:195:2 --z0 570:630:4 --settle 5 --measure 70 "
                          "--ramp-time 5 --progress never --threads 1 -o ");
}

TEST(Signals, RobotLyapunovAndContinueLeaveNothingAndReplaceNothing) {
  struct Case {
    std::string name, args;
    bool opens_output_first;  // else: wait for its first line on stderr
  };
  const Case cases[] = {
      {"robot", "robot --preset C1 --t-end 5e4", true},
      {"lyapunov", "lyapunov --preset C1 --duration 5e5 --running {dir}/running.csv", true},
      {"continue", "continue --preset C1 --param z0 --to 100 --ds 1e-3 --ds-max 1e-3", false},
  };
  for (const auto& c : cases) {
    for (int sig : {SIGINT, SIGTERM}) {
      TempDir dir(c.name);
      const auto out = dir / "out.csv";
      std::ofstream(out) << "old\n";
      std::string args = c.args;
      if (const auto at = args.find("{dir}"); at != std::string::npos)
        args.replace(at, 5, dir.path.string());
      const auto err = fs::temp_directory_path() /
                       ("stsp_sig_err_" + std::to_string(::getpid()) + c.name);
      const pid_t pid = spawn(args + " -o " + out.string(), err);
      const bool started = c.opens_output_first
                               ? wait_until(pid, [&] { return has_temporary(dir.path); })
                               : wait_until(pid, [&] { return !slurp(err).empty(); });
      ASSERT_TRUE(started) << c.name << " ended before it could be interrupted: " << slurp(err);
      ::kill(pid, sig);
      expect_died_of(stsp_test::wait_cli(pid), sig, c.name);
      EXPECT_EQ(dir.names(), std::vector<std::string>{"out.csv"}) << c.name;
      EXPECT_EQ(slurp(out), "old\n") << c.name;
      fs::remove(err);
    }
  }
}
