#pragma once
// Tabular output shared by every command: an aligned text table for people,
// CSV and JSON for programs, written to a stream (an OutputFile's, see
// stsp/io/output_file.hpp).
#include <cstdint>
#include <iosfwd>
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
  // json_metadata: a JSON object; when given, the JSON format writes
  // {"metadata": <it>, "rows": [...]} instead of a bare array of rows.
  TableWriter(std::ostream& out, Format format, std::vector<std::string> columns,
              int precision = 10, std::string json_metadata = "");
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
  std::string json_metadata_;
  bool widths_fixed_ = false, finished_ = false;
  std::size_t rows_ = 0;
};

}  // namespace stsp
