#pragma once
// The report layer: every result the toolkit prints is a Record, a row of
// named cells whose names come from one column vocabulary (vocabulary.hpp),
// so the same quantity has the same name in every command. A ReportWriter
// writes records as an aligned table, CSV or JSON (with a metadata block).
//
// Typical use (a command):
//   std::vector<report::Record> rows = ...;          // from report::*_record()
//   report::ReportWriter w(out, format, report::columns_of(rows), precision, meta);
//   for (const auto& r : rows) w.write(r);
//   w.finish();
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include "stsp/io/table.hpp"

namespace stsp {
class Model;
}

namespace stsp::report {

// One row of named cells, in the order they were set. Names are checked
// against the vocabulary when they are set: an unknown name is a programming
// error (std::logic_error), not a user's.
class Record {
 public:
  // A cell of a plain column, e.g. set("period_s", T).
  Record& set(std::string_view column, Cell value);
  // Doubles that are not finite become empty cells (a value that does not exist).
  Record& num(std::string_view column, double value);
  // A cell of an indexed column: tmpl holds "{k}", e.g. set_k("mu{k}_abs", 1, v).
  Record& set_k(std::string_view tmpl, int k, Cell value);
  Record& num_k(std::string_view tmpl, int k, double value);
  // A cell of a column named after a model variable or parameter: tmpl holds
  // "{state}", "{observable}" or "{parameter}", e.g. set_var("{state}_mean", "x1", v).
  Record& set_var(std::string_view tmpl, std::string_view name, Cell value);
  Record& num_var(std::string_view tmpl, std::string_view name, double value);

  const std::vector<std::pair<std::string, Cell>>& cells() const { return cells_; }
  std::vector<std::string> names() const;
  // The cell of a column, or nullptr.
  const Cell* find(std::string_view column) const;
  // Appends the other record's cells (names must not repeat).
  Record& append(const Record& other);

 private:
  Record& put(std::string name, Cell value);
  std::vector<std::pair<std::string, Cell>> cells_;
  // The names, once a record is wide (a network of many neurons has 5N + 1
  // columns): the check against repeats stays O(1) per cell.
  std::unordered_set<std::string> index_;
};

// The record's cells in the order of `columns` (missing ones empty); a cell
// outside them is a programming error. O(columns) when the record's cells
// come in the columns' order, as every row of one table does.
std::vector<Cell> cells_in_order(const Record& r, const std::vector<std::string>& columns);

// Columns of a set of records: the union of their names in order of first
// appearance.
std::vector<std::string> columns_of(const std::vector<Record>& rows);

// The model parameters of one parameter set, for the metadata.
struct SetParameters {
  std::string set;
  std::vector<std::pair<std::string, double>> values;
};

// What produced a table, written as the JSON output's "metadata" block:
// {"toolkit": "stsp", "version": ..., "command": ..., "parameters": {set: {name: value}}}.
struct Metadata {
  std::string command;  // the command line, e.g. "stsp orbit --preset C1"
  std::vector<SetParameters> parameters;
  std::string json() const;
};

// The present value of every parameter of `m`, in its order, under `set`.
SetParameters set_parameters(const std::string& set, const Model& m);

// Writes records to a fixed list of columns: a column missing from a record
// is an empty cell; a record cell outside the columns is a programming error.
class ReportWriter {
 public:
  ReportWriter(std::ostream& out, Format format, std::vector<std::string> columns, int precision,
               const Metadata& meta);
  void write(const Record& r);
  void finish();
  const std::vector<std::string>& columns() const { return table_.columns(); }

 private:
  TableWriter table_;
};

// Writes `rows` under the columns of columns_of(rows) and finishes the table.
void write_records(std::ostream& out, Format format, int precision,
                   const std::vector<Record>& rows, const Metadata& meta);

}  // namespace stsp::report
