#include "stsp/io/table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <ostream>

#include "stsp/core/error.hpp"
#include "stsp/io/csv.hpp"

namespace stsp {

Format parse_format(const std::string& name) {
  if (name == "table") return Format::Table;
  if (name == "csv") return Format::Csv;
  if (name == "json") return Format::Json;
  throw InputError(fmt::format("unknown output format '{}' (known: table, csv, json)", name));
}

std::string format_name(Format f) {
  switch (f) {
    case Format::Table: return "table";
    case Format::Csv: return "csv";
    case Format::Json: return "json";
  }
  return "?";
}

namespace {
constexpr std::size_t kWidthSampleRows = 2000;
}  // namespace

TableWriter::TableWriter(std::ostream& out, Format format, std::vector<std::string> columns,
                         int precision, std::string json_metadata)
    : out_(out), format_(format), columns_(std::move(columns)), precision_(precision),
      json_metadata_(std::move(json_metadata)) {
  widths_.resize(columns_.size());
  for (std::size_t i = 0; i < columns_.size(); ++i) widths_[i] = columns_[i].size();
  if (format_ == Format::Csv) {
    CsvWriter(out_).row(columns_);
  } else if (format_ == Format::Json) {
    out_ << (json_metadata_.empty() ? "[" : "{\"metadata\": " + json_metadata_ + ",\n\"rows\": [");
  }
}

TableWriter::~TableWriter() {
  // finish() is normally called explicitly; the destructor must not throw.
  try {
    if (!finished_ && std::uncaught_exceptions() == 0) finish();
  } catch (...) {
  }
}

std::string format_cell(const Cell& c, int precision) {
  if (std::holds_alternative<std::monostate>(c)) return "";
  if (const auto* d = std::get_if<double>(&c)) {
    if (std::isnan(*d)) return "nan";
    return fmt::format("{:.{}g}", *d, precision);
  }
  if (const auto* i = std::get_if<std::int64_t>(&c)) return std::to_string(*i);
  return std::get<std::string>(c);
}

void TableWriter::row(const std::vector<Cell>& cells) {
  if (cells.size() != columns_.size())
    throw Error(fmt::format("internal: table row has {} cells for {} columns", cells.size(),
                            columns_.size()));
  ++rows_;
  if (format_ == Format::Csv) {
    std::vector<std::string> t;
    t.reserve(cells.size());
    for (const auto& c : cells) t.push_back(format_cell(c, precision_));
    CsvWriter(out_).row(t);
    return;
  }
  if (format_ == Format::Json) {
    nlohmann::ordered_json obj;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      if (const auto* d = std::get_if<double>(&c)) obj[columns_[i]] = std::isfinite(*d) ? nlohmann::ordered_json(*d) : nlohmann::ordered_json();
      else if (const auto* n = std::get_if<std::int64_t>(&c)) obj[columns_[i]] = *n;
      else if (const auto* s = std::get_if<std::string>(&c)) obj[columns_[i]] = *s;
      else obj[columns_[i]] = nullptr;
    }
    out_ << (rows_ > 1 ? ",\n " : "\n ") << obj.dump();
    return;
  }
  std::vector<std::string> t;
  t.reserve(cells.size());
  for (const auto& c : cells) t.push_back(format_cell(c, precision_));
  if (!widths_fixed_) {
    for (std::size_t i = 0; i < t.size(); ++i) widths_[i] = std::max(widths_[i], t[i].size());
    buffer_.push_back(std::move(t));
    if (buffer_.size() >= kWidthSampleRows) flush_buffer();
    return;
  }
  for (std::size_t i = 0; i < t.size(); ++i)
    out_ << (i ? "  " : "") << fmt::format("{:>{}}", t[i], widths_[i]);
  out_ << '\n';
}

void TableWriter::flush_buffer() {
  if (widths_fixed_) return;
  widths_fixed_ = true;
  for (std::size_t i = 0; i < columns_.size(); ++i)
    out_ << (i ? "  " : "") << fmt::format("{:>{}}", columns_[i], widths_[i]);
  out_ << '\n';
  for (const auto& t : buffer_) {
    for (std::size_t i = 0; i < t.size(); ++i)
      out_ << (i ? "  " : "") << fmt::format("{:>{}}", t[i], widths_[i]);
    out_ << '\n';
  }
  buffer_.clear();
}

void TableWriter::finish() {
  if (finished_) return;
  finished_ = true;
  if (format_ == Format::Table) flush_buffer();
  if (format_ == Format::Json)
    out_ << (rows_ ? "\n]" : "]") << (json_metadata_.empty() ? "\n" : "}\n");
  out_.flush();
}

}  // namespace stsp
