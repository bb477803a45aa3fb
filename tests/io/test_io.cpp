#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"
#include "stsp/io/table.hpp"

using namespace stsp;
namespace fs = std::filesystem;

TEST(Table, WritesCsvJsonAndAlignedText) {
  const std::vector<Cell> row{std::string("C1"), 1.5, std::int64_t{3}, Cell{}};
  std::ostringstream csv, json, text;
  for (auto [os, f] : {std::pair<std::ostringstream*, Format>{&csv, Format::Csv},
                       {&json, Format::Json}, {&text, Format::Table}}) {
    TableWriter w(*os, f, {"set", "x", "n", "missing"});
    w.row(row);
    w.finish();
  }
  EXPECT_EQ(csv.str(), "set,x,n,missing\nC1,1.5,3,\n");
  EXPECT_EQ(json.str(), "[\n {\"set\":\"C1\",\"x\":1.5,\"n\":3,\"missing\":null}\n]\n");
  EXPECT_EQ(text.str(), "set    x  n  missing\n C1  1.5  3         \n");
  std::ostringstream bad;
  TableWriter w(bad, Format::Csv, {"a", "b"});
  EXPECT_THROW(w.row({1.0}), Error);
}

TEST(OutputFile, AppearsOnlyOnCommit) {
  const fs::path dir = fs::temp_directory_path() / "stsp_test_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.csv";
  {
    OutputFile out(target.string());
    out.stream() << "half";
    // destroyed without commit: as if an error had been thrown
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir)) << "temporary file left behind";
  {
    OutputFile out(target.string());
    out.stream() << "whole\n";
    out.commit();
  }
  std::ifstream in(target);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "whole");
  EXPECT_THROW(OutputFile((dir / "no" / "such" / "dir.csv").string()), InputError);
  EXPECT_THROW(OutputFile(dir.string()), InputError);
  fs::remove_all(dir);
}

TEST(Parse, RejectsNonNumbersAndNonFinite) {
  EXPECT_EQ(parse_double("2.5", "w0"), 2.5);
  EXPECT_EQ(parse_double(" 1e3 ", "w0"), 1000.0);
  for (const char* bad : {"", "abc", "1.5x", "nan", "inf", "-inf", "1e999"}) {
    EXPECT_THROW(parse_double(bad, "w0"), InputError) << bad;
  }
  try {
    parse_double("abc", "z0");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "z0 = 'abc' is not a finite number");
  }
  EXPECT_EQ(parse_double_list("1,2,3", "x0").size(), 3u);
  EXPECT_THROW(parse_double_list("1,,3", "x0"), InputError);
}
