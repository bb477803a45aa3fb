// The scan machinery with a cheap, deterministic line function: ordering for
// any thread count, resume after an interruption, shards and their merge.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

#include "cli_run.hpp"
#include "scratch.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/version.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/scan/engine.hpp"

using namespace stsp;
namespace fs = std::filesystem;

using stsp_test::slurp;

namespace {

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("stsp_test_scan_" + std::to_string(::getpid()) + "_" + name);
}

constexpr int kLines = 7, kLength = 5;

ScanRun make_run(const fs::path& path, int threads, ShardSpec shard = {}) {
  ScanRun r;
  r.definition = "test grid a=0:1:7 b=0:1:5";
  r.columns = {"a", "b", "kind", "value"};
  r.text_columns = {"kind"};
  r.lines = kLines;
  r.line_length = kLength;
  r.threads = threads;
  r.shard = shard;
  r.path = path.string();
  return r;
}

// Each point depends on the previous one along the line, like continuation;
// later lines finish first so the threads complete out of order.
std::vector<std::vector<Cell>> line_rows(int line, std::atomic<int>* calls = nullptr) {
  if (calls) ++*calls;
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * (kLines - line)));
  std::vector<std::vector<Cell>> rows;
  double carry = line;
  for (int k = 0; k < kLength; ++k) {
    carry = std::sin(carry * 1.7 + k);
    const bool failed = (line * kLength + k) % 11 == 3;
    rows.push_back({line / 6.0, k / 4.0, failed ? Cell(std::string("failed: no \"luck\", sorry"))
                                                : Cell(std::string("cycle")),
                    failed ? Cell() : Cell(carry)});
  }
  return rows;
}

std::string full_scan(const fs::path& path, int threads) {
  fs::remove(path);
  run_scan(make_run(path, threads), [](int l) { return line_rows(l); });
  return slurp(path);
}

// The file cut after `rows` data rows plus `extra` bytes of the next row.
void truncate_after(const fs::path& path, const std::string& full, int rows, int extra) {
  std::size_t pos = 0;
  for (int k = 0; k < 2 + rows; ++k) pos = full.find('\n', pos) + 1;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << full.substr(0, pos + extra);
}

}  // namespace

TEST(ScanAxis, ParsesRangesAndRejectsBadOnes) {
  const auto a = ScanAxis::parse("w0", "150:300:4");
  EXPECT_EQ(a.count, 4);
  EXPECT_DOUBLE_EQ(a.value(0), 150);
  EXPECT_DOUBLE_EQ(a.value(1), 200);
  EXPECT_EQ(a.value(3), 300);
  EXPECT_EQ(ScanAxis::parse("w0", a.spec()).spec(), a.spec());
  EXPECT_EQ(ScanAxis::parse("umax", "4").count, 1);
  for (const char* bad : {"1:2", "1:2:0", "1:2:2.5", "a:2:3", "1:2:3:4", "1:2:1"})
    EXPECT_THROW(ScanAxis::parse("w0", bad), InputError) << bad;
  EXPECT_THROW(ShardSpec::parse("3/2"), InputError);
  EXPECT_THROW(ShardSpec::parse("0/2"), InputError);
  EXPECT_EQ(ShardSpec::parse("2/5").text(), "2/5");
}

TEST(Scan, OutputIsIdenticalForAnyThreadCount) {
  const auto p = temp("threads.csv");
  const std::string one = full_scan(p, 1);
  EXPECT_EQ(full_scan(p, 3), one);
  EXPECT_EQ(full_scan(p, 8), one);
  // Header, columns, one row per grid point in index order.
  EXPECT_EQ(one.rfind(fmt::format("# stsp-scan v2; shard 1/1; grid 7x5; precision 10; text "
                                   "columns 4; stsp {}; test grid",
                                   stsp::version()),
                       0),
            0u)
      << one;
  const auto table = CsvTable::parse(one, p.string());
  EXPECT_EQ(table.header_line(), 2);
  EXPECT_EQ(table.columns(), (std::vector<std::string>{"index", "a", "b", "kind", "value"}));
  ASSERT_EQ(table.size(), static_cast<std::size_t>(kLines * kLength));
  for (int i = 0; i < kLines * kLength; ++i) EXPECT_EQ(table[i].integer("index"), i);
  EXPECT_EQ(table[3].text("kind"), "failed: no \"luck\", sorry");
  EXPECT_NE(one.find("\"failed: no \"\"luck\"\", sorry\","), std::string::npos);
  fs::remove(p);
}

TEST(Scan, InterruptedAndResumedEqualsUninterrupted) {
  const auto p = temp("resume.csv");
  const std::string full = full_scan(p, 2);
  // Cut inside the first line, on a line boundary, inside a later line, with
  // and without a half-written row, and after the last row.
  for (int rows : {0, 3, kLength, 2 * kLength + 2, kLines * kLength - 1, kLines * kLength})
    for (int extra : {0, 4}) {
      if (rows == kLines * kLength && extra) continue;
      truncate_after(p, full, rows, extra);
      auto run = make_run(p, 2);
      run.resume = true;
      std::atomic<int> calls{0};
      const auto sum = run_scan(run, [&](int l) { return line_rows(l, &calls); });
      EXPECT_EQ(slurp(p), full) << rows << " rows + " << extra << " bytes";
      EXPECT_EQ(sum.rows_skipped, rows);
      EXPECT_EQ(sum.rows_written, kLines * kLength - rows);
      // Only the line that was cut and the ones after it are recomputed.
      EXPECT_EQ(calls.load(), kLines - rows / kLength) << rows;
    }
  fs::remove(p);
}

TEST(Scan, RefusesToOverwriteOrResumeAnotherScan) {
  const auto p = temp("guard.csv");
  const std::string full = full_scan(p, 1);
  EXPECT_THROW(run_scan(make_run(p, 1), [](int l) { return line_rows(l); }), InputError);
  auto other = make_run(p, 1);
  other.resume = true;
  other.definition = "test grid a=0:2:7 b=0:1:5";
  EXPECT_THROW(run_scan(other, [](int l) { return line_rows(l); }), InputError);
  EXPECT_EQ(slurp(p), full);  // untouched
  fs::remove(p);
}

TEST(Scan, ShardsMergeIntoTheUnshardedTable) {
  const auto p = temp("whole.csv");
  const std::string full = full_scan(p, 1);
  std::vector<std::string> parts;
  for (int i = 1; i <= 3; ++i) {
    const auto sp = temp("shard" + std::to_string(i) + ".csv");
    fs::remove(sp);
    run_scan(make_run(sp, 2, ShardSpec{i, 3}), [](int l) { return line_rows(l); });
    parts.push_back(sp.string());
  }
  const auto merged = temp("merged.csv");
  // Any order of the inputs.
  merge_scan_files({parts[2], parts[0], parts[1]}, merged.string());
  EXPECT_EQ(slurp(merged), full);
  EXPECT_THROW(merge_scan_files({parts[0], parts[1]}, merged.string()), InputError);
  EXPECT_THROW(merge_scan_files({parts[0], parts[1], parts[1]}, merged.string()), InputError);
  // A shard cut short is refused, then accepted once resumed.
  const std::string s2 = slurp(parts[1]);
  truncate_after(parts[1], s2, 2, 3);
  EXPECT_THROW(merge_scan_files(parts, merged.string()), InputError);
  truncate_after(parts[1], s2, 2, 0);
  EXPECT_THROW(merge_scan_files(parts, merged.string()), InputError);
  auto run = make_run(parts[1], 1, ShardSpec{2, 3});
  run.resume = true;
  run_scan(run, [](int l) { return line_rows(l); });
  merge_scan_files(parts, merged.string());
  EXPECT_EQ(slurp(merged), full);
  for (const auto& s : parts) fs::remove(s);
  fs::remove(merged);
  fs::remove(p);
}

TEST(Scan, AnExceptionStopsTheScanLeavingAResumablePrefix) {
  const auto p = temp("error.csv");
  const std::string full = full_scan(p, 1);
  fs::remove(p);
  EXPECT_THROW(run_scan(make_run(p, 2),
                        [](int l) {
                          if (l == 4) throw NumericalError("line 4 broke");
                          return line_rows(l);
                        }),
               NumericalError);
  const std::string prefix = slurp(p);
  EXPECT_EQ(full.compare(0, prefix.size(), prefix), 0);
  EXPECT_LT(prefix.size(), full.size());
  auto run = make_run(p, 2);
  run.resume = true;
  run_scan(run, [](int l) { return line_rows(l); });
  EXPECT_EQ(slurp(p), full);
  fs::remove(p);
}

namespace {

// The message of the InputError `f` throws, or "(accepted)".
template <class F>
std::string refusal(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// `full` with its data row `row` (0-based) replaced by `text`.
std::string with_row(const std::string& full, int row, const std::string& text) {
  std::size_t pos = 0;
  for (int k = 0; k < 2 + row; ++k) pos = full.find('\n', pos) + 1;
  return full.substr(0, pos) + text + full.substr(full.find('\n', pos));
}

}  // namespace

// A run stopped before its header was complete (a full disk, a kill at the
// start) leaves a file with no row: --resume starts it again.
TEST(Scan, ResumeStartsAgainFromAHeaderCutShort) {
  const auto p = temp("cut_header.csv");
  const std::string full = full_scan(p, 1);
  for (std::size_t keep : {std::size_t{0}, std::size_t{10}, full.find('\n') + 1,
                           full.find('\n', full.find('\n') + 1)}) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << full.substr(0, keep);
    EXPECT_THROW(run_scan(make_run(p, 1), [](int l) { return line_rows(l); }), InputError);
    auto run = make_run(p, 1);
    run.resume = true;
    const auto sum = run_scan(run, [](int l) { return line_rows(l); });
    EXPECT_EQ(slurp(p), full) << keep;
    EXPECT_EQ(sum.rows_skipped, 0);
  }
  fs::remove(p);
}

TEST(Scan, ResumeRefusesEveryCorruptRowWithItsLine) {
  const auto p = temp("corrupt.csv");
  const std::string full = full_scan(p, 1);
  // Row 6 (line 9) is "6,0.1666666667,0.25,cycle,<value>".
  const std::pair<std::string, std::string> cases[] = {
      {"6,0.1666666667", ":9: 2 fields, but the scan has 5 columns"},
      {"6,0,0,cycle,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16", ":9: 20 fields"},
      {"6,0.1666666667,0.25,cycle,1.2.3", ":9: column 5 (value): '1.2.3' is not a number"},
      {"6,0.1666666667,zero,cycle,1", ":9: column 3 (b): 'zero' is not a number"},
      {"six,0.1666666667,0.25,cycle,1", ":9: column 1 (index): 'six' is not a whole number"},
      {"6,0.1666666667,0.25,cy\"cle,1", ":9: column 4: a quote inside an unquoted field"},
      {"7,0.1666666667,0.25,cycle,1", ":9: row 7 has index 7, expected 6"},
      {"# a comment", ":9: a comment line among the rows"},
      {"", ":9: 1 fields"},
  };
  for (const auto& [row, needle] : cases) {
    const std::string bad = with_row(full, 6, row);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bad;
    auto run = make_run(p, 1);
    run.resume = true;
    const std::string e = refusal([&] { run_scan(run, [](int l) { return line_rows(l); }); });
    EXPECT_NE(e.find(p.string() + needle), std::string::npos) << row << ": " << e;
    EXPECT_EQ(slurp(p), bad) << row;  // untouched
  }
  // nan, inf and empty cells are what the scan itself writes: accepted.
  const std::string odd = with_row(with_row(full, 6, "6,nan,-inf,cycle,"), 7, "7,inf,1e300,x,0");
  std::ofstream(p, std::ios::binary | std::ios::trunc) << odd;
  auto run = make_run(p, 1);
  run.resume = true;
  EXPECT_EQ(refusal([&] { run_scan(run, [](int l) { return line_rows(l); }); }), "(accepted)");
  fs::remove(p);
}

TEST(Scan, ResumeRefusesAFileOfAnotherPrecisionOptionOrVersion) {
  const auto p = temp("other.csv");
  const std::string full = full_scan(p, 1);
  auto expect_refused = [&](const std::string& file, ScanRun run, const std::string& needle) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << file;
    run.resume = true;
    const std::string e = refusal([&] { run_scan(run, [](int l) { return line_rows(l); }); });
    EXPECT_NE(e.find(needle), std::string::npos) << e;
    EXPECT_EQ(slurp(p), file);
  };
  auto six = make_run(p, 1);
  six.precision = 6;
  expect_refused(full, six, "'precision 10' in the file, 'precision 6' in this run");
  auto other = make_run(p, 1);
  other.definition = "test grid a=0:1:7 b=0:1:5 tol=2";
  expect_refused(full, other, "'(end)' in the file, 'tol=2' in this run");
  auto text = make_run(p, 1);
  text.text_columns = {"kind", "value"};
  expect_refused(full, text, "'text columns 4' in the file, 'text columns 4,5' in this run");
  std::string old = full;
  const std::string version = fmt::format("; stsp {};", stsp::version());
  old.replace(old.find(version), version.size(), "; stsp 0.0.0-other;");
  expect_refused(old, make_run(p, 1),
                 fmt::format("'stsp 0.0.0-other' in the file, 'stsp {}' in this run", stsp::version()));
  std::string v1 = full;
  v1.replace(0, v1.find(';'), "# stsp-scan v1");
  expect_refused(v1, make_run(p, 1), "of another format ('stsp-scan v1')");
  expect_refused("index,a,b,kind,value\n" + full.substr(full.find('\n') + 1), make_run(p, 1),
                 "no complete header");
  fs::remove(p);
}

TEST(Scan, MergeRefusesShardsThatDifferOrHoldBadRows) {
  std::vector<fs::path> parts;
  std::vector<std::string> text;
  for (int i = 1; i <= 2; ++i) {
    parts.push_back(temp("m" + std::to_string(i) + ".csv"));
    fs::remove(parts.back());
    run_scan(make_run(parts.back(), 1, ShardSpec{i, 2}), [](int l) { return line_rows(l); });
    text.push_back(slurp(parts.back()));
  }
  const auto merged = temp("m.csv");
  fs::remove(merged);
  auto merge = [&] {
    return refusal([&] { merge_scan_files({parts[0].string(), parts[1].string()}, merged.string()); });
  };
  ASSERT_EQ(merge(), "(accepted)");
  fs::remove(merged);
  // Shard 2 again with 6 digits.
  fs::remove(parts[1]);
  auto six = make_run(parts[1], 1, ShardSpec{2, 2});
  six.precision = 6;
  run_scan(six, [](int l) { return line_rows(l); });
  EXPECT_NE(merge().find("'precision 6' in '" + parts[1].string() + "', 'precision 10' in '" +
                         parts[0].string() + "'"),
            std::string::npos)
      << merge();
  // Shard 2 with a corrupt value, a short row, a row of shard 1.
  const std::pair<std::string, std::string> cases[] = {
      {"5,0.1666666667,0,cycle,0.5x", ":3: column 5 (value): '0.5x' is not a number"},
      {"5,0.1666666667", ":3: 2 fields"},
      {"0,0,0,cycle,1", ":3: grid index 0 is not one of shard 2/2 of the 7x5 grid"},
  };
  for (const auto& [row, needle] : cases) {
    std::ofstream(parts[1], std::ios::binary | std::ios::trunc) << with_row(text[1], 0, row);
    EXPECT_NE(merge().find(parts[1].string() + needle), std::string::npos) << row << ": " << merge();
  }
  EXPECT_FALSE(fs::exists(merged));
  for (const auto& f : parts) fs::remove(f);
}

// ---------------------------------------------------------------- stsp scan

namespace {

int run_cli(const std::string& args) {
  const std::string cmd = std::string(STSP_CLI_PATH) + " " + args + " 2>/dev/null";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

const std::string kGrid = "scan --w0 185:195:2 --z0 560:640:3 --progress never";

}  // namespace

TEST(ScanCli, ShardsMergeAndResumeGiveTheUnshardedTable) {
  const auto whole = temp("cli_whole.csv"), a = temp("cli_a.csv"), b = temp("cli_b.csv"),
             merged = temp("cli_merged.csv");
  for (const auto& f : {whole, a, b, merged}) fs::remove(f);
  ASSERT_EQ(run_cli(kGrid + " --threads 2 -o " + whole.string()), 0);
  const std::string full = slurp(whole);
  // Every grid point is a classified row: the C1 neighbourhood oscillates.
  EXPECT_EQ(std::count(full.begin(), full.end(), '\n'), 2 + 6);
  EXPECT_EQ(full.find(",failed,"), std::string::npos);
  EXPECT_NE(full.find(",cycle,continued,"), std::string::npos);
  ASSERT_EQ(run_cli(kGrid + " --shard 1/2 --threads 2 -o " + a.string()), 0);
  ASSERT_EQ(run_cli(kGrid + " --shard 2/2 --threads 1 -o " + b.string()), 0);
  ASSERT_EQ(run_cli("scan --merge " + b.string() + " " + a.string() + " -o " + merged.string()), 0);
  EXPECT_EQ(slurp(merged), full);
  // Interrupted in the middle of a row, then resumed.
  truncate_after(whole, full, 4, 7);
  EXPECT_EQ(run_cli(kGrid + " -o " + whole.string()), 2);  // refuses to overwrite
  ASSERT_EQ(run_cli(kGrid + " --resume -o " + whole.string()), 0);
  EXPECT_EQ(slurp(whole), full);
  // A resume with another definition is refused and leaves the file alone.
  EXPECT_EQ(run_cli("scan --w0 185:195:2 --z0 560:650:3 --resume -o " + whole.string()), 2);
  for (const char* other : {" --t-max 250", " --precision 9", " --lyapunov-duration 100",
                            " --seed 2", " --umax 1.5", " --along w0"})
    EXPECT_EQ(run_cli(kGrid + other + " --resume -o " + whole.string()), 2) << other;
  EXPECT_EQ(slurp(whole), full);
  // A shard written with other digits is refused by the merge, in one line.
  fs::remove(b);
  ASSERT_EQ(run_cli(kGrid + " --shard 2/2 --precision 6 -o " + b.string()), 0);
  fs::remove(merged);
  const auto m = stsp_test::run_cli("scan --merge " + a.string() + " " + b.string() + " -o " +
                                    merged.string());
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("'precision 6' in '" + b.string() + "', 'precision 10' in '" + a.string()),
            std::string::npos)
      << m.err;
  EXPECT_EQ(std::count(m.err.begin(), m.err.end(), '\n'), 1) << m.err;
  EXPECT_FALSE(fs::exists(merged));
  for (const auto& f : {whole, a, b, merged}) fs::remove(f);
}

#include "stsp/scan/phase_scan.hpp"

// A point with no periodic return is classified by its Lyapunov spectrum. At
// U_max = 4, (w0, z0) = (180, 50) the isolated network is chaotic (λ1 ≈ 0.33
// with a zero exponent beside it); with the spectrum switched off the same
// point stays "unresolved".
TEST(PhaseScan, AperiodicPointsAreClassifiedByTheirLyapunovSpectrum) {
  stsp::StspParameters base;
  base.umax = 4;
  const auto w0 = stsp::ScanAxis::parse("w0", "180"), z0 = stsp::ScanAxis::parse("z0", "50");
  auto kind_and_reason = [&](double duration) {
    stsp::PhaseScanOptions o;
    o.lyapunov_duration = duration;
    const stsp::PhaseScan scan(base, w0, z0, o);
    const auto point = scan.line(0).at(0);
    return std::make_pair(point.kind, point.note);
  };
  const auto [kind, reason] = kind_and_reason(200.0);
  EXPECT_EQ(kind, "chaos") << reason;
  EXPECT_NE(reason.find("lyapunov chaos: l1 = "), std::string::npos) << reason;
  EXPECT_EQ(kind_and_reason(0.0).first, "unresolved");
}
