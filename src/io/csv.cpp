#include "stsp/io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <ostream>

#include "stsp/core/error.hpp"

namespace stsp {

std::string csv_field(std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(field);
  std::string q = "\"";
  for (char c : field) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

std::string csv_record(const std::vector<std::string>& fields) {
  if (fields.size() == 1 && fields[0].empty()) return "\"\"";
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) s += ',';
    if (i == 0 && !fields[0].empty() && fields[0][0] == '#' &&
        fields[0].find_first_of(",\"\n\r") == std::string::npos)
      s += '"' + fields[0] + '"';
    else
      s += csv_field(fields[i]);
  }
  return s;
}

void CsvWriter::row(const std::vector<std::string>& fields) { out_ << csv_record(fields) << '\n'; }

CsvReader::CsvReader(std::string_view text, std::string source, CsvDialect dialect)
    : text_(text), source_(std::move(source)), dialect_(dialect) {}

std::optional<CsvRecord> CsvReader::next() {
  const std::size_t n = text_.size();
  auto line_break_at = [&](std::size_t p) {
    return text_[p] == '\n' || (text_[p] == '\r' && p + 1 < n && text_[p + 1] == '\n');
  };
  auto break_length = [&](std::size_t p) -> std::size_t { return text_[p] == '\r' ? 2 : 1; };
  while (pos_ < n) {
    CsvRecord r;
    r.begin = pos_;
    r.line = line_;
    if (dialect_.comments && text_[pos_] == '#') {
      const std::size_t nl = text_.find('\n', pos_);
      std::size_t stop = nl == std::string_view::npos ? n : nl;
      r.terminated = nl != std::string_view::npos;
      r.end = r.terminated ? nl + 1 : n;
      if (r.terminated) ++line_;
      pos_ = r.end;
      if (stop > r.begin + 1 && text_[stop - 1] == '\r') --stop;
      if (!dialect_.report_comments) continue;
      r.comment = true;
      r.fields.emplace_back(text_.substr(r.begin + 1, stop - r.begin - 1));
      return r;
    }
    if (dialect_.skip_blank_lines && line_break_at(pos_)) {
      pos_ += break_length(pos_);
      ++line_;
      continue;
    }
    std::size_t p = pos_;
    auto fail = [&](const std::string& what) {
      throw InputError(fmt::format("{}:{}: column {}: {}", source_, line_, r.fields.size() + 1, what));
    };
    for (;;) {  // one field per pass
      std::string field;
      bool record_done = false;
      if (p < n && text_[p] == '"') {
        ++p;
        for (;;) {
          if (p >= n) {
            r.open_quote = true;
            break;
          }
          if (text_[p] == '"') {
            if (p + 1 < n && text_[p + 1] == '"') {
              field += '"';
              p += 2;
              continue;
            }
            ++p;
            break;
          }
          if (text_[p] == '\n') ++line_;
          field += text_[p++];
        }
        if (!r.open_quote && p < n && text_[p] != ',' && !line_break_at(p))
          fail("text after the closing quote of a quoted field");
      } else {
        while (p < n && text_[p] != ',' && !line_break_at(p)) {
          if (text_[p] == '"') fail("a quote inside an unquoted field (quote the whole field)");
          field += text_[p++];
        }
      }
      r.fields.push_back(std::move(field));
      if (p >= n) {
        r.terminated = false;
        record_done = true;
      } else if (text_[p] == ',') {
        ++p;
      } else {  // a line break
        p += break_length(p);
        ++line_;
        record_done = true;
      }
      if (record_done) break;
    }
    r.end = p;
    pos_ = p;
    return r;
  }
  return std::nullopt;
}

// ------------------------------------------------------------------ rows

namespace {

// Trims spaces, accepts a leading '+', and needs the whole text to parse.
std::optional<double> parse_number(const std::string& text) {
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  if (b < e && *b == '+' && (e - b < 2 || b[1] != '-')) ++b;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (b == e || ec != std::errc() || ptr != e) return std::nullopt;
  return v;
}

}  // namespace

std::size_t CsvHeader::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw InputError(
      fmt::format("{}: no column '{}' (columns: {})", source, name, fmt::join(columns, ", ")));
}

bool CsvHeader::has(std::string_view name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

std::string CsvRow::where(std::size_t column) const {
  const auto& cols = header_->columns;
  if (column < cols.size())
    return fmt::format("{}:{}: column {} ({})", header_->source, line_, column + 1, cols[column]);
  return fmt::format("{}:{}: column {}", header_->source, line_, column + 1);
}

const std::string& CsvRow::text(std::size_t column) const {
  if (column >= fields_.size())
    throw InputError(fmt::format("{}: missing (the row has {} fields)", where(column),
                                 fields_.size()));
  return fields_[column];
}

const std::string& CsvRow::text(std::string_view name) const { return text(header_->index_of(name)); }

double CsvRow::any_number(std::size_t column) const {
  const std::string& t = text(column);
  const auto v = parse_number(t);
  if (!v) throw InputError(fmt::format("{}: '{}' is not a number", where(column), t));
  return *v;
}

double CsvRow::number(std::size_t column) const {
  const double v = any_number(column);
  if (!std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not a finite number", where(column), text(column)));
  return v;
}

double CsvRow::number(std::string_view name) const { return number(header_->index_of(name)); }

std::int64_t CsvRow::integer(std::size_t column) const {
  const std::string& t = text(column);
  const char* b = t.data();
  const char* e = b + t.size();
  if (b < e && *b == '+') ++b;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (b == e || ec != std::errc() || ptr != e)
    throw InputError(fmt::format("{}: '{}' is not a whole number", where(column), t));
  return v;
}

std::int64_t CsvRow::integer(std::string_view name) const { return integer(header_->index_of(name)); }

// ------------------------------------------------------------------ table

CsvTable CsvTable::parse(std::string_view text, std::string source, CsvDialect dialect) {
  dialect.report_comments = false;
  CsvReader reader(text, source, dialect);
  CsvTable t;
  auto header = std::make_shared<CsvHeader>();
  header->source = std::move(source);
  bool have_header = false;
  while (auto rec = reader.next()) {
    if (rec->open_quote)
      throw InputError(fmt::format("{}:{}: column {}: the quoted field is not closed",
                                   header->source, rec->line, rec->fields.size()));
    if (!have_header) {
      have_header = true;
      t.header_line_ = rec->line;
      for (std::size_t i = 0; i < rec->fields.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
          if (rec->fields[i] == rec->fields[j])
            throw InputError(fmt::format("{}:{}: column {} ({}) repeats the name of column {}",
                                         header->source, rec->line, i + 1, rec->fields[i], j + 1));
      header->columns = std::move(rec->fields);
      continue;
    }
    if (rec->fields.size() != header->columns.size())
      throw InputError(fmt::format("{}:{}: {} fields, but the header (line {}) has {} columns",
                                   header->source, rec->line, rec->fields.size(), t.header_line_,
                                   header->columns.size()));
    t.rows_.push_back(CsvRow(header, std::move(rec->fields), rec->line));
  }
  if (!have_header) throw InputError(fmt::format("{}: no header line", header->source));
  t.header_ = std::move(header);
  return t;
}

CsvTable CsvTable::read(const std::filesystem::path& path, CsvDialect dialect) {
  return parse(read_text_file(path, "CSV file"), path.string(), dialect);
}

std::string read_text_file(const std::filesystem::path& path, const std::string& what) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    throw InputError(fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(errno)));
  std::string text;
  char buf[65536];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, got);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed)
    throw InputError(fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(err)));
  return text;
}

}  // namespace stsp
