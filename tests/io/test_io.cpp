#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "stsp/core/error.hpp"
#include "stsp/io/csv.hpp"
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

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Csv, WriterQuotesOnlyWhatRfc4180Needs) {
  EXPECT_EQ(csv_field("plain text; 1.5e-3"), "plain text; 1.5e-3");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_record({"1", "", "x,y"}), "1,,\"x,y\"");
  // Neither a comment nor a blank line when read back.
  EXPECT_EQ(csv_record({"#1", "2"}), "\"#1\",2");
  EXPECT_EQ(csv_record({"2", "#1"}), "2,#1");
  EXPECT_EQ(csv_record({""}), "\"\"");
}

TEST(Csv, WhatTheWriterWritesTheReaderReadsBack) {
  const std::vector<std::vector<std::string>> rows{
      {"name", "note", "value"},
      {"#hash", "a \"quoted\", comma", "1"},
      {"", "line\nbreak\r\nand CRLF", "-2.5e-300"},
      {"x", "", ""}};
  std::ostringstream out;
  CsvWriter w(out);
  for (const auto& r : rows) w.row(r);
  const auto t = CsvTable::parse(out.str(), "round trip");
  ASSERT_EQ(t.columns(), rows[0]);
  ASSERT_EQ(t.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(t[i].fields(), rows[i + 1]) << i;
  // Line numbers count the line breaks inside quoted fields.
  EXPECT_EQ(t[0].line(), 2);
  EXPECT_EQ(t[1].line(), 3);
  EXPECT_EQ(t[2].line(), 6);
  const std::vector<std::string> one{""};
  std::ostringstream single;
  CsvWriter(single).row({"only"});
  CsvWriter(single).row(one);
  EXPECT_EQ(CsvTable::parse(single.str(), "one column")[0].fields(), one);
}

TEST(Csv, ReaderSkipsCommentsAndBlankLinesAndAcceptsCrlf) {
  const std::string text =
      "# a comment, with a comma\r\n\r\nname,w0\r\n\n# another\nC1,190\r\nS2,\"240\"";
  const auto t = CsvTable::parse(text, "mem.csv");
  EXPECT_EQ(t.header_line(), 3);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"name", "w0"}));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].text("name"), "C1");
  EXPECT_EQ(t[0].number("w0"), 190.0);
  EXPECT_EQ(t[0].line(), 6);
  EXPECT_EQ(t[1].integer("w0"), 240);  // the last record needs no line break
  EXPECT_EQ(t[1].line(), 7);
}

TEST(Csv, TypedCellsNameSourceLineAndColumn) {
  const std::string text = "# presets\nname,umax,w0\nC1,1,190\nC2,1,x\nC3,1,inf\nC4,1.5,nan\n";
  const auto t = CsvTable::parse(text, "presets.csv");
  EXPECT_EQ(error_of([&] { (void)t[1].number("w0"); }),
            "presets.csv:4: column 3 (w0): 'x' is not a number");
  EXPECT_EQ(error_of([&] { (void)t[2].number("w0"); }),
            "presets.csv:5: column 3 (w0): 'inf' is not a finite number");
  EXPECT_TRUE(std::isinf(t[2].any_number(2)));
  EXPECT_TRUE(std::isnan(t[3].any_number(2)));
  EXPECT_EQ(error_of([&] { (void)t[3].integer("umax"); }),
            "presets.csv:6: column 2 (umax): '1.5' is not a whole number");
  EXPECT_EQ(error_of([&] { (void)t[0].text("z0"); }),
            "presets.csv: no column 'z0' (columns: name, umax, w0)");
  EXPECT_EQ(error_of([&] { (void)t[0].text(std::size_t{7}); }),
            "presets.csv:3: column 8: missing (the row has 3 fields)");
}

TEST(Csv, MalformedTextIsRefusedWithItsLineAndColumn) {
  const std::pair<std::string, std::string> cases[] = {
      {"a,b\n1,2\n3\n", "t.csv:3: 1 fields, but the header (line 1) has 2 columns"},
      {"a,b\n1,2,3\n", "t.csv:2: 3 fields, but the header (line 1) has 2 columns"},
      {"a,b\n1,x\"y\n", "t.csv:2: column 2: a quote inside an unquoted field"},
      {"a,b\n\"1\"x,2\n", "t.csv:2: column 1: text after the closing quote"},
      {"a,b\n1,\"open\nstill open\n", "t.csv:2: column 2: the quoted field is not closed"},
      {"a,a\n", "t.csv:1: column 2 (a) repeats the name of column 1"},
      {"# only a comment\n\n", "t.csv: no header line"},
  };
  for (const auto& [text, message] : cases)
    EXPECT_EQ(error_of([&] { (void)CsvTable::parse(text, "t.csv"); }).rfind(message, 0), 0u)
        << text << " -> " << error_of([&] { (void)CsvTable::parse(text, "t.csv"); });
  EXPECT_EQ(error_of([] { (void)CsvTable::read("/no/such/file.csv"); }),
            "cannot read CSV file '/no/such/file.csv': No such file or directory");
}

TEST(Csv, RecordReaderReportsCommentsOffsetsAndACutLastLine) {
  const std::string text = "# head\nindex,v\n0,\"a\nb\"\n1,2\n2,\"cut";
  CsvReader r(text, "scan.csv", CsvDialect{.report_comments = true});
  const auto head = r.next();
  ASSERT_TRUE(head && head->comment);
  EXPECT_EQ(head->fields.at(0), " head");
  const auto cols = r.next();
  ASSERT_TRUE(cols && !cols->comment);
  EXPECT_EQ(cols->line, 2);
  const auto r0 = r.next();
  ASSERT_TRUE(r0);
  EXPECT_EQ(r0->fields, (std::vector<std::string>{"0", "a\nb"}));
  EXPECT_EQ(text.substr(r0->begin, r0->end - r0->begin), "0,\"a\nb\"\n");
  const auto r1 = r.next();
  ASSERT_TRUE(r1);
  EXPECT_EQ(r1->line, 5);
  EXPECT_TRUE(r1->terminated);
  const auto cut = r.next();
  ASSERT_TRUE(cut);
  EXPECT_FALSE(cut->terminated);
  EXPECT_TRUE(cut->open_quote);
  EXPECT_EQ(cut->begin, r1->end);
  EXPECT_FALSE(r.next());
}
