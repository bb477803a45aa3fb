#include "stsp/report/record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "stsp/core/version.hpp"
#include "stsp/model/model.hpp"
#include "stsp/report/vocabulary.hpp"

namespace stsp::report {

namespace {

void require_known(std::string_view tmpl) {
  if (!find_column(tmpl))
    throw std::logic_error(fmt::format("column '{}' is not in the report vocabulary", tmpl));
}

std::string substitute(std::string_view tmpl, std::string_view key, std::string_view value) {
  std::string s(tmpl);
  const auto at = s.find(key);
  if (at == std::string::npos)
    throw std::logic_error(fmt::format("column template '{}' has no {}", tmpl, key));
  s.replace(at, key.size(), value);
  return s;
}

Cell finite_or_empty(double v) { return std::isfinite(v) ? Cell(v) : Cell(); }

}  // namespace

Record& Record::put(std::string name, Cell value) {
  constexpr std::size_t kIndexFrom = 32;
  bool repeated = false;
  if (cells_.size() < kIndexFrom) {
    for (const auto& c : cells_) repeated = repeated || c.first == name;
  } else {
    if (index_.empty())
      for (const auto& c : cells_) index_.insert(c.first);
    repeated = !index_.insert(name).second;
  }
  if (repeated) throw std::logic_error(fmt::format("column '{}' set twice", name));
  cells_.emplace_back(std::move(name), std::move(value));
  return *this;
}

Record& Record::set(std::string_view column, Cell value) {
  require_known(column);
  return put(std::string(column), std::move(value));
}

Record& Record::num(std::string_view column, double value) {
  return set(column, finite_or_empty(value));
}

Record& Record::set_k(std::string_view tmpl, int k, Cell value) {
  require_known(tmpl);
  return put(substitute(tmpl, "{k}", std::to_string(k)), std::move(value));
}

Record& Record::num_k(std::string_view tmpl, int k, double value) {
  return set_k(tmpl, k, finite_or_empty(value));
}

Record& Record::set_var(std::string_view tmpl, std::string_view name, Cell value) {
  require_known(tmpl);
  for (const char* key : {"{state}", "{observable}", "{parameter}"})
    if (tmpl.find(key) != std::string_view::npos)
      return put(substitute(tmpl, key, name), std::move(value));
  throw std::logic_error(fmt::format("column template '{}' names no variable", tmpl));
}

Record& Record::num_var(std::string_view tmpl, std::string_view name, double value) {
  return set_var(tmpl, name, finite_or_empty(value));
}

std::vector<std::string> Record::names() const {
  std::vector<std::string> n;
  n.reserve(cells_.size());
  for (const auto& c : cells_) n.push_back(c.first);
  return n;
}

const Cell* Record::find(std::string_view column) const {
  for (const auto& c : cells_)
    if (c.first == column) return &c.second;
  return nullptr;
}

Record& Record::append(const Record& other) {
  for (const auto& c : other.cells_) put(c.first, c.second);
  return *this;
}

std::vector<std::string> columns_of(const std::vector<Record>& rows) {
  std::vector<std::string> cols;
  std::unordered_set<std::string> seen;
  for (const auto& r : rows)
    for (const auto& c : r.cells())
      if (seen.insert(c.first).second) cols.push_back(c.first);
  return cols;
}

std::string Metadata::json() const {
  nlohmann::ordered_json j;
  j["toolkit"] = "stsp";
  j["version"] = version();
  j["command"] = command;
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  for (const auto& s : parameters) {
    nlohmann::ordered_json q = nlohmann::ordered_json::object();
    for (const auto& [k, v] : s.values) q[k] = v;
    p[s.set] = q;
  }
  j["parameters"] = p;
  return j.dump();
}

ReportWriter::ReportWriter(std::ostream& out, Format format, std::vector<std::string> columns,
                           int precision, const Metadata& meta)
    : table_(out, format, std::move(columns), precision, meta.json()) {}

std::vector<Cell> cells_in_order(const Record& r, const std::vector<std::string>& columns) {
  std::vector<Cell> row(columns.size());
  std::size_t next = 0;  // where the cell is if the record follows the columns' order
  for (const auto& [name, value] : r.cells()) {
    if (next < columns.size() && columns[next] == name) {
      row[next++] = value;
      continue;
    }
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end())
      throw std::logic_error(fmt::format("record column '{}' is not among the table's", name));
    next = static_cast<std::size_t>(it - columns.begin());
    row[next++] = value;
  }
  return row;
}

void ReportWriter::write(const Record& r) { table_.row(cells_in_order(r, table_.columns())); }

void ReportWriter::finish() { table_.finish(); }

SetParameters set_parameters(const std::string& set, const Model& m) {
  SetParameters s;
  s.set = set;
  for (const auto& name : m.parameter_names()) s.values.emplace_back(name, m.parameter(name));
  return s;
}

void write_records(std::ostream& out, Format format, int precision,
                   const std::vector<Record>& rows, const Metadata& meta) {
  ReportWriter w(out, format, columns_of(rows), precision, meta);
  for (const auto& r : rows) w.write(r);
  w.finish();
}

}  // namespace stsp::report
