#pragma once
// CSV as the toolkit writes and reads it, RFC 4180: records end with a line
// break, fields are separated by commas, a field holding a comma, a quote or
// a line break is enclosed in quotes and its quotes are doubled. On top of
// the RFC the reader skips lines starting with '#' (comments) and blank lines,
// and accepts CRLF line breaks. Every reading error is an InputError that
// names the source, the line and the column, e.g.
//   presets.csv:4: column 3 (w0): 'x' is not a number
//
//   CsvTable t = CsvTable::read("data/presets.csv");
//   for (const CsvRow& r : t.rows()) use(r.text("name"), r.number("w0"));
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stsp {

// ------------------------------------------------------------------ writing

// The field as it appears in a record: quoted when it holds ',', '"', CR or LF.
std::string csv_field(std::string_view field);

// One record without its line break. The first field is also quoted when it
// starts with '#', and a record of one empty field is written as "", so that a
// reader does not take the record for a comment or a blank line.
std::string csv_record(const std::vector<std::string>& fields);

class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}
  void row(const std::vector<std::string>& fields);  // a record and '\n'

 private:
  std::ostream& out_;
};

// ------------------------------------------------------------------ reading

struct CsvDialect {
  bool comments = true;          // a line starting with '#' is a comment
  bool report_comments = false;  // CsvReader::next returns comments instead of skipping them
  bool skip_blank_lines = true;  // otherwise a blank line is a record of one empty field
};

struct CsvRecord {
  std::vector<std::string> fields;  // a comment: one field, its text after the '#'
  bool comment = false;
  int line = 0;                     // line of the source the record starts on, from 1
  std::size_t begin = 0, end = 0;   // its bytes in the source, line break included
  bool terminated = true;           // ended by a line break, not by the end of the source
  bool open_quote = false;          // the source ended inside a quoted field
};

// Record by record, for files that are more than a table (a header comment,
// rows that must be copied byte for byte, a last line cut short).
class CsvReader {
 public:
  // `text` must outlive the reader; `source` names it in error messages.
  CsvReader(std::string_view text, std::string source, CsvDialect dialect = {});
  // The next record, or nullopt at the end of the source. Throws InputError on
  // a quote inside an unquoted field or text after a closing quote. A source
  // that ends inside a record gives that record with terminated = false.
  std::optional<CsvRecord> next();
  const std::string& source() const { return source_; }

 private:
  std::string_view text_;
  std::string source_;
  CsvDialect dialect_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// The column names of a table and the name of its source, shared by its rows.
struct CsvHeader {
  std::string source;
  std::vector<std::string> columns;
  std::size_t index_of(std::string_view name) const;  // InputError if absent
  bool has(std::string_view name) const;
};

class CsvRow {
 public:
  CsvRow(std::shared_ptr<const CsvHeader> header, std::vector<std::string> fields, int line)
      : header_(std::move(header)), fields_(std::move(fields)), line_(line) {}
  int line() const { return line_; }
  std::size_t size() const { return fields_.size(); }
  const std::vector<std::string>& fields() const { return fields_; }
  // Cells by 0-based column index or by column name; InputError naming the
  // source, line and column for a missing column or a cell that does not parse.
  const std::string& text(std::size_t column) const;
  const std::string& text(std::string_view name) const;
  double number(std::size_t column) const;  // a finite number
  double number(std::string_view name) const;
  double any_number(std::size_t column) const;  // also nan, inf and -inf
  std::int64_t integer(std::size_t column) const;
  std::int64_t integer(std::string_view name) const;
  // "source:line: column k (name)", for messages about this cell.
  std::string where(std::size_t column) const;

 private:
  std::shared_ptr<const CsvHeader> header_;
  std::vector<std::string> fields_;
  int line_ = 0;
};

// A header record and rows of as many fields.
class CsvTable {
 public:
  static CsvTable parse(std::string_view text, std::string source, CsvDialect dialect = {});
  static CsvTable read(const std::filesystem::path& path, CsvDialect dialect = {});

  const std::string& source() const { return header_->source; }
  const std::vector<std::string>& columns() const { return header_->columns; }
  int header_line() const { return header_line_; }
  bool has_column(std::string_view name) const { return header_->has(name); }
  std::size_t column(std::string_view name) const { return header_->index_of(name); }
  const std::vector<CsvRow>& rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  const CsvRow& operator[](std::size_t i) const { return rows_.at(i); }

 private:
  std::shared_ptr<const CsvHeader> header_;
  std::vector<CsvRow> rows_;
  int header_line_ = 0;
};

// The whole of a file, for readers; InputError "cannot read <what> '<path>': <reason>".
std::string read_text_file(const std::filesystem::path& path, const std::string& what);

}  // namespace stsp
