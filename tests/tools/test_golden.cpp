// Every subcommand's output against the golden files in tests/golden/, which
// were recorded before the code moved into its present layout and the columns
// got their present names: digit for digit, for every column the golden file
// has (under its present name; columns added since are not compared). The
// golden files that depend on random draws were recorded anew once, when the
// random module replaced the standard library's distributions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "stsp/io/csv.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kGolden = std::string(STSP_SOURCE_DIR) + "/tests/golden/";

// Old column name -> present name.
std::string present_name(const std::string& old) {
  static const std::map<std::string, std::string> renamed = {
      {"lyap_leading", "lambda1"}, {"lyap_leading_se", "lambda1_se"}, {"lyap_verdict", "verdict"},
      {"orbit_kind", "kind"}, {"orbit_period_s", "period_s"}, {"orbit_stability", "stability"},
      {"orbit_symmetry", "symmetry"}, {"trivial_align", "mu_trivial_align"},
      {"lead_kind", "mu_lead_kind"}, {"eq_lead_re", "eig_lead_re"}, {"eq_lead_im", "eig_lead_im"},
      {"sum", "lambda_sum"}, {"sum_minus_divergence", "lambda_sum_minus_divergence"},
      {"nearest_zero", "lambda_nearest_zero"}, {"mean_interval", "mean_interval_s"},
      {"period", "period_s"}, {"outside", "unstable"}, {"mult1_abs", "mu_lead_abs"},
      {"mult1_arg", "mu_lead_arg"}, {"mult2_abs", "mu_second_abs"}, {"mult2_arg", "mu_second_arg"},
      {"trivial_dist", "mu_trivial_err"}, {"lead_re", "eig_lead_re"}, {"lead_im", "eig_lead_im"},
      {"omega", "hopf_omega"}, {"norm", "state_norm"}, {"mult_abs", "mu_lead_abs"},
      {"mult_arg", "mu_lead_arg"}, {"leading_kind", "mu_lead_kind"}, {"x_amplitude", "amplitude"},
      {"eq_max_re", "eig_lead_re"}, {"reason", "note"}, {"max_slider_error", "max_slider_error_m"}};
  if (const auto it = renamed.find(old); it != renamed.end()) return it->second;
  static const std::pair<std::regex, std::string> patterns[] = {
      {std::regex("^exp([0-9]+)$"), "floquet$1"}, {std::regex("^re([0-9]+)$"), "eig$1_re"},
      {std::regex("^im([0-9]+)$"), "eig$1_im"}, {std::regex("^se([0-9]+)$"), "lambda$1_se"}};
  for (const auto& [re, to] : patterns)
    if (std::regex_match(old, re)) return std::regex_replace(old, re, to);
  return old;
}

struct Golden {
  std::string file, args;
};

void PrintTo(const Golden& g, std::ostream* os) { *os << "stsp " << g.args; }

std::vector<Golden> golden_commands() {
  std::ifstream in(kGolden + "commands.txt");
  std::vector<Golden> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Golden g;
    s >> g.file;
    std::getline(s >> std::ws, g.args);
    out.push_back(g);
  }
  return out;
}

}  // namespace

class GoldenOutput : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenOutput, EqualsTheRecordedOutput) {
  const Golden& g = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("stsp_golden_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The scan writes its own file (-o scan.csv); everything else writes stdout.
  std::string args = g.args;
  if (const auto at = args.find("-o scan.csv"); at != std::string::npos)
    args.replace(at, 11, "-o " + (dir / "scan.csv").string());
  const auto r = stsp_test::run_cli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = g.file == "scan.csv" ? stsp::read_text_file(dir / "scan.csv", "scan")
                                                : r.out;
  const auto now = stsp::CsvTable::parse(text, "stsp " + g.args);
  const auto then = stsp::CsvTable::read(kGolden + g.file);
  ASSERT_EQ(now.size(), then.size()) << "rows";
  for (std::size_t c = 0; c < then.columns().size(); ++c) {
    const std::string name = present_name(then.columns()[c]);
    ASSERT_TRUE(now.has_column(name)) << then.columns()[c] << " -> " << name;
    const std::size_t k = now.column(name);
    for (std::size_t i = 0; i < then.size(); ++i)
      EXPECT_EQ(now[i].text(k), then[i].text(c)) << g.file << " row " << i << " column " << name;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(EverySubcommand, GoldenOutput, ::testing::ValuesIn(golden_commands()),
                         [](const ::testing::TestParamInfo<Golden>& i) {
                           return i.param.file.substr(0, i.param.file.find('.'));
                         });
