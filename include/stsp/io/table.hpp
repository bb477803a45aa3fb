#pragma once
// Tabular output shared by every command: an aligned text table for people,
// CSV and JSON for programs, written atomically to a file or to stdout.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace stsp {

enum class Format { Table, Csv, Json };
Format parse_format(const std::string& name);  // "table", "csv", "json"
std::string format_name(Format f);

// An empty cell (std::monostate) is written as "" / null: used for values
// that do not exist for a row, e.g. a period of an equilibrium.
using Cell = std::variant<std::monostate, double, std::int64_t, std::string>;

// A cell as text, the same in every format: numbers with `precision`
// significant digits, NaN as "nan", an empty cell as "".
std::string format_cell(const Cell& c, int precision);

class TableWriter {
 public:
  TableWriter(std::ostream& out, Format format, std::vector<std::string> columns,
              int precision = 10);
  ~TableWriter();
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;

  void row(const std::vector<Cell>& cells);  // throws if the cell count is wrong
  void finish();                             // idempotent

  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void flush_buffer();
  std::ostream& out_;
  Format format_;
  std::vector<std::string> columns_;
  int precision_;
  // The aligned format learns its column widths from the first rows.
  std::vector<std::vector<std::string>> buffer_;
  std::vector<std::size_t> widths_;
  bool widths_fixed_ = false, finished_ = false;
  std::size_t rows_ = 0;
};

// Writes to a temporary file next to `path` and renames it into place on
// commit(), so a failure never leaves a half-written file behind. An empty
// path or "-" means standard output.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::ostream& stream();
  void commit();  // throws InputError if the data could not be written

 private:
  std::filesystem::path path_, tmp_;
  std::unique_ptr<std::ofstream> file_;
  bool to_stdout_ = false, committed_ = false;
};

}  // namespace stsp
