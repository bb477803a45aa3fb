// The bad-input corpus (bad_inputs.tsv): every row runs the `stsp` binary as
// a user would, in a scratch directory holding one file, and checks the exit
// status, the one-line message and its word, an empty stdout, and that no
// file appeared or changed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

using stsp_test::slurp;

namespace {

struct BadInput {
  int line = 0, status = 0;
  std::string word, args;
};

// CTest lists each row by its command line.
void PrintTo(const BadInput& b, std::ostream* os) { *os << "stsp " << b.args; }

std::vector<BadInput> corpus() {
  std::ifstream in(std::string(STSP_SOURCE_DIR) + "/tests/tools/bad_inputs.tsv");
  std::vector<BadInput> rows;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    const auto a = text.find('\t'), b = text.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) {
      ADD_FAILURE() << "bad_inputs.tsv:" << line << ": needs three tab-separated fields";
      continue;
    }
    rows.push_back({line, std::stoi(text.substr(0, a)), text.substr(a + 1, b - a - 1),
                    text.substr(b + 1)});
  }
  return rows;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, OneLineRightStatusNoFile) {
  const BadInput& c = GetParam();
  const fs::path dir =
      fs::temp_directory_path() / ("stsp_bad_" + std::to_string(::getpid()) + "_" + std::to_string(c.line));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string keep = "keep,me\n1,2\n";
  std::ofstream(dir / "keep.csv") << keep;
  const std::string args = replace_all(replace_all(c.args, "{dir}", dir.string()), "{src}",
                                       STSP_SOURCE_DIR);
  const auto r = stsp_test::run_cli(args);
  SCOPED_TRACE("bad_inputs.tsv:" + std::to_string(c.line) + ": stsp " + args);
  EXPECT_EQ(r.status, c.status) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(c.word), std::string::npos) << "message lacks '" << c.word << "': " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  EXPECT_EQ(files, std::vector<std::string>{"keep.csv"});
  EXPECT_EQ(slurp(dir / "keep.csv"), keep);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputs, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<BadInput>& i) {
                           return "line" + std::to_string(i.param.line);
                         });
