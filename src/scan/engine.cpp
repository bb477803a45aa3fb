#include "stsp/scan/engine.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/core/version.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/io/output_file.hpp"
#include "stsp/io/parse.hpp"

namespace stsp {

namespace fs = std::filesystem;

double ScanAxis::value(int k) const {
  if (count == 1) return lo;
  if (k == count - 1) return hi;  // exact end point, whatever the rounding
  return lo + (hi - lo) * k / (count - 1);
}

ScanAxis ScanAxis::parse(const std::string& name, const std::string& spec) {
  ScanAxis a;
  a.name = name;
  const auto parts = split(spec, ':');
  const std::string what = "--" + name;
  if (parts.size() == 1) {
    a.lo = a.hi = parse_double(parts[0], what);
    return a;
  }
  if (parts.size() != 3)
    throw InputError(fmt::format("{} '{}' must be lo:hi:count or a single value", what, spec));
  a.lo = parse_double(parts[0], what + " lo");
  a.hi = parse_double(parts[1], what + " hi");
  const double c = parse_double(parts[2], what + " count");
  if (c != std::floor(c) || c < 1 || c > 1e7)
    throw InputError(fmt::format("{} count '{}' must be a whole number in 1..1e7", what, parts[2]));
  a.count = static_cast<int>(c);
  if (a.count == 1 && a.lo != a.hi)
    throw InputError(fmt::format("{} '{}' has one point but lo != hi", what, spec));
  return a;
}

std::string ScanAxis::spec() const { return fmt::format("{:.17g}:{:.17g}:{}", lo, hi, count); }

ShardSpec ShardSpec::parse(const std::string& spec) {
  const auto parts = split(spec, '/');
  auto whole = [&](const std::string& s) {
    const double v = parse_double(s, "--shard");
    if (v != std::floor(v) || v < 1 || v > 1e6)
      throw InputError(fmt::format("--shard '{}' must be i/n with 1 <= i <= n", spec));
    return static_cast<int>(v);
  };
  if (parts.size() != 2) throw InputError(fmt::format("--shard '{}' must be i/n", spec));
  ShardSpec s{whole(parts[0]), whole(parts[1])};
  if (s.index > s.count)
    throw InputError(fmt::format("--shard '{}' must be i/n with 1 <= i <= n", spec));
  return s;
}

std::string ShardSpec::text() const { return fmt::format("{}/{}", index, count); }

namespace {

// The first line of a row file.
struct ScanHeader {
  ShardSpec shard;
  int lines = 0, line_length = 0, precision = 0;
  std::vector<int> text_columns;  // column numbers as the CSV reader counts them (index = 1)
  std::string toolkit, definition;

  static constexpr std::string_view kMagic = "# stsp-scan v2";

  std::string text() const {
    std::string text_list = text_columns.empty() ? "none" : fmt::format("{}", fmt::join(text_columns, ","));
    return fmt::format("{}; shard {}; grid {}x{}; precision {}; text columns {}; stsp {}; {}", kMagic,
                       shard.text(), lines, line_length, precision, text_list, toolkit, definition);
  }

  static ScanHeader parse(const std::string& line, const std::string& path) {
    auto bad = [&](const std::string& why) {
      return InputError(fmt::format("{}:1: {} (not a header this toolkit writes)", path, why));
    };
    if (line.rfind("# stsp-scan ", 0) != 0)
      throw InputError(fmt::format("'{}' is not an stsp scan file (line 1 does not start with "
                                   "'# stsp-scan')",
                                   path));
    if (line.rfind(std::string(kMagic) + ";", 0) != 0)
      throw InputError(fmt::format("'{}' is a scan file of another format ('{}'); this toolkit "
                                   "reads '{}': run the scan again",
                                   path, line.substr(2, line.find(';') - 2), kMagic.substr(2)));
    // Five items, then the definition, which may itself hold "; ".
    std::vector<std::string> items;
    std::size_t pos = kMagic.size() + 2;
    for (int i = 0; i < 5; ++i) {
      const auto semi = line.find("; ", pos);
      if (semi == std::string::npos) throw bad("too few items");
      items.push_back(line.substr(pos, semi - pos));
      pos = semi + 2;
    }
    auto value = [&](int i, std::string_view label) {
      const std::string& it = items[static_cast<std::size_t>(i)];
      if (it.rfind(std::string(label) + " ", 0) != 0)
        throw bad(fmt::format("item {} is '{}', not '{} ...'", i + 2, it, label));
      return it.substr(label.size() + 1);
    };
    auto whole = [&](const std::string& text, const std::string& what, int lo) {
      try {
        const double v = parse_double(text, what);
        if (v == std::floor(v) && v >= lo && v <= 1e9) return static_cast<int>(v);
      } catch (const InputError&) {
      }
      throw bad(fmt::format("{} '{}' is not a whole number >= {}", what, text, lo));
    };
    ScanHeader h;
    const auto shard = split(value(0, "shard"), '/');
    if (shard.size() != 2) throw bad(fmt::format("shard '{}' is not i/n", value(0, "shard")));
    h.shard = {whole(shard[0], "shard index", 1), whole(shard[1], "shard count", 1)};
    if (h.shard.index > h.shard.count) throw bad(fmt::format("shard {} is not i/n", h.shard.text()));
    const auto grid = split(value(1, "grid"), 'x');
    if (grid.size() != 2) throw bad(fmt::format("grid '{}' is not LxM", value(1, "grid")));
    h.lines = whole(grid[0], "grid lines", 1);
    h.line_length = whole(grid[1], "grid line length", 1);
    if (static_cast<double>(h.lines) * h.line_length > limits::kMaxScanPoints)
      throw bad(fmt::format("grid {}x{} exceeds the limit of {:.4g} points", h.lines,
                            h.line_length, limits::kMaxScanPoints));
    h.precision = whole(value(2, "precision"), "precision", 1);
    const std::string texts = value(3, "text columns");
    if (texts != "none")
      for (const auto& c : split(texts, ',')) h.text_columns.push_back(whole(c, "text column", 2));
    h.toolkit = value(4, "stsp");
    h.definition = line.substr(pos);
    return h;
  }
};

// The first item in which two headers differ, as it reads in each of them;
// nothing if they agree. The shard index is compared only with `shard_index`.
std::optional<std::pair<std::string, std::string>> header_difference(const ScanHeader& a,
                                                                      const ScanHeader& b,
                                                                      bool shard_index) {
  auto item = [](const ScanHeader& h, int i) -> std::string {
    switch (i) {
      case 0: return fmt::format("shard count {}", h.shard.count);
      case 1: return fmt::format("shard {}", h.shard.text());
      case 2: return fmt::format("grid {}x{}", h.lines, h.line_length);
      case 3: return fmt::format("precision {}", h.precision);
      case 4: return fmt::format("text columns {}", fmt::join(h.text_columns, ","));
      default: return fmt::format("stsp {}", h.toolkit);
    }
  };
  for (int i = 0; i < 6; ++i) {
    if (i == 1 && !shard_index) continue;
    if (item(a, i) != item(b, i)) return std::make_pair(item(a, i), item(b, i));
  }
  // The definition: its first word that differs.
  const auto wa = split(a.definition, ' '), wb = split(b.definition, ' ');
  for (std::size_t i = 0; i < std::max(wa.size(), wb.size()); ++i) {
    const std::string x = i < wa.size() ? wa[i] : "(end)", y = i < wb.size() ? wb[i] : "(end)";
    if (x != y) return std::make_pair(x, y);
  }
  return std::nullopt;
}

std::vector<std::string> columns_fields(const std::vector<std::string>& columns) {
  std::vector<std::string> f{"index"};
  f.insert(f.end(), columns.begin(), columns.end());
  return f;
}

// The grid indices a shard writes, in file order.
std::vector<long> shard_indices(int lines, int line_length, const ShardSpec& shard) {
  std::vector<long> idx;
  for (int l = 0; l < lines; ++l)
    if (shard.owns(l))
      for (int k = 0; k < line_length; ++k) idx.push_back(static_cast<long>(l) * line_length + k);
  return idx;
}

// The complete rows of a row file. A last line without its line break (the
// run was stopped while writing it) is not a row: `truncated` is set and
// `complete_bytes` is where that line starts.
struct RowFile {
  std::string header;                // the first line
  std::vector<std::string> columns;  // of the second line
  std::vector<CsvRow> rows;
  std::uintmax_t complete_bytes = 0;
  bool truncated = false;
};

RowFile parse_row_file(const std::string& text, const std::string& path) {
  CsvReader reader(text, path, CsvDialect{.comments = true, .report_comments = true,
                                          .skip_blank_lines = false});
  RowFile f;
  const auto head = reader.next();
  const auto cols = head && head->comment && head->terminated ? reader.next() : std::nullopt;
  if (!cols || cols->comment || !cols->terminated)
    throw InputError(fmt::format("scan file '{}' has no complete header (2 lines expected)", path));
  f.header = "#" + head->fields.at(0);
  f.columns = cols->fields;
  f.complete_bytes = cols->end;
  const auto header = std::make_shared<const CsvHeader>(CsvHeader{path, f.columns});
  while (auto rec = reader.next()) {
    if (!rec->terminated) {
      f.truncated = true;
      break;
    }
    if (rec->comment)
      throw InputError(fmt::format("{}:{}: a comment line among the rows", path, rec->line));
    f.rows.emplace_back(header, std::move(rec->fields), rec->line);
    f.complete_bytes = rec->end;
  }
  return f;
}

RowFile read_row_file(const std::string& path) {
  return parse_row_file(read_text_file(path, "scan file"), path);
}

long row_index(const CsvRow& row) { return static_cast<long>(row.integer(0)); }

std::string row_text(const CsvRow& row) { return csv_record(row.fields()); }

// Every row has one field per column, a whole-number index and, in each
// column that is not text, nothing or a number (nan and inf included: the
// scan writes them).
void check_rows(const RowFile& f, const ScanHeader& h, const std::string& path) {
  const std::size_t n = f.columns.size();
  if (n == 0 || f.columns[0] != "index")
    throw InputError(fmt::format("{}:2: the first column is '{}', not 'index'", path,
                                 n ? f.columns[0] : std::string()));
  std::vector<bool> text(n, false);
  for (int c : h.text_columns) {
    if (static_cast<std::size_t>(c) > n)
      throw InputError(fmt::format("{}:1: text column {} is beyond the {} columns of line 2", path,
                                   c, n));
    text[static_cast<std::size_t>(c - 1)] = true;
  }
  for (const CsvRow& row : f.rows) {
    if (row.size() != n)
      throw InputError(fmt::format("{}:{}: {} fields, but the scan has {} columns", path,
                                   row.line(), row.size(), n));
    (void)row.integer(0);
    for (std::size_t c = 1; c < n; ++c)
      if (!text[c] && !row.text(c).empty()) (void)row.any_number(c);
  }
}

class Progress {
 public:
  Progress(bool on, long total) : on_(on), total_(total), start_(clock::now()), last_(start_) {}
  void update(long done, bool force = false) {
    if (!on_) return;
    const auto now = clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double f = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    const int width = 30, filled = static_cast<int>(f * width);
    const double secs = std::chrono::duration<double>(now - start_).count();
    std::cerr << fmt::format("\r[{}{}] {:5.1f}% {}/{} points, {:.1f} s", std::string(filled, '#'),
                             std::string(width - filled, ' '), 100 * f, done, total_, secs)
              << std::flush;
  }
  void finish(long done) {
    if (!on_) return;
    update(done, true);
    std::cerr << '\n';
  }

 private:
  using clock = std::chrono::steady_clock;
  bool on_;
  long total_;
  clock::time_point start_, last_;
};

}  // namespace

long check_scan_file(const std::string& text, const std::string& source) {
  const RowFile f = parse_row_file(text, source);
  const ScanHeader h = ScanHeader::parse(f.header, source);
  check_rows(f, h, source);
  return static_cast<long>(f.rows.size());
}

ScanSummary run_scan(const ScanRun& run, const ScanLineFunction& line_fn) {
  if (run.lines < 1 || run.line_length < 1)
    throw InputError(fmt::format("scan grid {} x {} is empty", run.lines, run.line_length));
  limits::check_limit(static_cast<double>(run.lines) * run.line_length, limits::kMaxScanPoints,
                      fmt::format("the scan grid {} x {}", run.lines, run.line_length),
                      "points", "a smaller grid, or several scans");
  if (run.threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", run.threads));
  if (run.shard.count > run.lines)
    throw InputError(fmt::format("--shard {} has more shards than the {} grid lines",
                                 run.shard.text(), run.lines));
  const bool to_stdout = run.path.empty() || run.path == "-";
  if (to_stdout && run.resume) throw InputError("--resume needs an output file (-o)");
  const std::vector<std::string> cols = columns_fields(run.columns);
  ScanHeader ours{run.shard, run.lines, run.line_length, run.precision, {},
                  version(), run.definition};
  for (const auto& t : run.text_columns) {
    const auto it = std::find(run.columns.begin(), run.columns.end(), t);
    if (it == run.columns.end())
      throw std::logic_error(fmt::format("scan text column '{}' is not a column", t));
    ours.text_columns.push_back(static_cast<int>(it - run.columns.begin()) + 2);
  }
  std::sort(ours.text_columns.begin(), ours.text_columns.end());
  const std::string header = ours.text();
  const std::vector<long> indices = shard_indices(run.lines, run.line_length, run.shard);

  ScanSummary sum;
  std::size_t done_rows = 0;  // rows of this shard already in the file
  const std::string head = header + '\n' + csv_record(cols) + '\n';
  std::unique_ptr<OutputFile> out;
  bool write_head = true, created = false;
  if (to_stdout) {
    out = std::make_unique<OutputFile>(run.path);
  } else {
    // A device or FIFO is written through; only a regular file is resumed.
    const bool exists = fs::exists(run.path), regular = fs::is_regular_file(run.path);
    if (exists && regular && !run.resume)
      throw InputError(fmt::format(
          "scan file '{}' exists: pass --resume to continue it, or remove it", run.path));
    if (run.resume && exists && !regular)
      throw InputError(fmt::format("--resume needs a regular file; '{}' is not one", run.path));
    if (run.resume && exists) {
      const std::string text = read_text_file(run.path, "scan file");
      // A header cut short (a full disk, a kill at the start) holds no row:
      // the file starts again.
      if (text.size() < head.size() && head.compare(0, text.size(), text) == 0) {
        fs::resize_file(run.path, 0);
      } else {
        const RowFile f = parse_row_file(text, run.path);
        const ScanHeader theirs = ScanHeader::parse(f.header, run.path);
        if (const auto d = header_difference(theirs, ours, true))
          throw InputError(fmt::format("scan file '{}' belongs to another scan: '{}' in the file, "
                                       "'{}' in this run",
                                       run.path, d->first, d->second));
        if (f.columns != cols)
          throw InputError(fmt::format("scan file '{}' has other columns than this scan", run.path));
        check_rows(f, theirs, run.path);
        if (f.rows.size() > indices.size())
          throw InputError(fmt::format("scan file '{}' has {} rows, more than the {} of the scan",
                                       run.path, f.rows.size(), indices.size()));
        for (std::size_t i = 0; i < f.rows.size(); ++i)
          if (row_index(f.rows[i]) != indices[i])
            throw InputError(fmt::format("{}:{}: row {} has index {}, expected {}", run.path,
                                         f.rows[i].line(), i + 1, row_index(f.rows[i]),
                                         indices[i]));
        done_rows = f.rows.size();
        write_head = false;
        if (f.truncated) fs::resize_file(run.path, f.complete_bytes);
      }
    }
    created = !exists;
    out = std::make_unique<OutputFile>(run.path, OutputFile::Mode::Append);
  }
  if (write_head) {
    try {
      out->stream() << head;
      out->flush();
    } catch (const InputError&) {
      // Not even the header fits: leave no file that would block a rerun.
      out.reset();
      if (created) fs::remove(run.path);
      throw;
    }
  }
  sum.rows_skipped = static_cast<long>(done_rows);

  // Lines still to compute, in file order. The first may be partly written:
  // it is recomputed whole (continuation along it needs its start) and only
  // its missing rows are written.
  std::vector<int> todo;
  long skip_in_first = 0;
  if (done_rows < indices.size()) {
    const int first_line = static_cast<int>(indices[done_rows] / run.line_length);
    skip_in_first = indices[done_rows] % run.line_length;
    for (int l = first_line; l < run.lines; ++l)
      if (run.shard.owns(l)) todo.push_back(l);
  }

  std::mutex mu;
  std::condition_variable cv;
  std::map<std::size_t, std::vector<std::vector<Cell>>> ready;  // by position in todo
  std::exception_ptr error;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  Progress progress(run.progress, static_cast<long>(indices.size()));
  long written_total = static_cast<long>(done_rows);
  progress.update(written_total, true);

  auto worker = [&] {
    for (;;) {
      if (stop) return;
      const std::size_t pos = next++;
      if (pos >= todo.size()) return;
      try {
        auto rows = line_fn(todo[pos]);
        if (rows.size() != static_cast<std::size_t>(run.line_length))
          throw std::logic_error(fmt::format("scan line {} produced {} rows, expected {}",
                                             todo[pos], rows.size(), run.line_length));
        std::lock_guard lk(mu);
        ready.emplace(pos, std::move(rows));
      } catch (...) {
        std::lock_guard lk(mu);
        if (!error) error = std::current_exception();
        stop = true;
      }
      cv.notify_all();
    }
  };

  const int nthreads = std::min<int>(run.threads, std::max<int>(1, static_cast<int>(todo.size())));
  {
    std::vector<std::jthread> pool;
    for (int i = 0; i < nthreads; ++i) pool.emplace_back(worker);
    // This thread is the collector: it writes lines strictly in order so the
    // file is always a prefix of the final one, whatever the scheduling.
    for (std::size_t pos = 0; pos < todo.size(); ++pos) {
      std::vector<std::vector<Cell>> rows;
      {
        std::unique_lock lk(mu);
        cv.wait(lk, [&] { return ready.count(pos) || error; });
        if (error && !ready.count(pos)) break;
        rows = std::move(ready[pos]);
        ready.erase(pos);
      }
      const long base = static_cast<long>(todo[pos]) * run.line_length;
      std::string chunk;
      std::vector<std::string> fields;
      for (std::size_t k = pos == 0 ? static_cast<std::size_t>(skip_in_first) : 0; k < rows.size();
           ++k) {
        fields.assign(1, std::to_string(base + static_cast<long>(k)));
        for (const Cell& c : rows[k]) fields.push_back(format_cell(c, run.precision));
        chunk += csv_record(fields);
        chunk += '\n';
        ++sum.rows_written;
      }
      try {
        out->stream() << chunk;
        out->flush();
      } catch (const InputError&) {
        stop = true;
        std::lock_guard lk(mu);
        if (!error) error = std::current_exception();
        break;
      }
      ++sum.lines_computed;
      written_total += static_cast<long>(rows.size()) - (pos == 0 ? skip_in_first : 0);
      progress.update(written_total);
    }
    stop = true;
  }  // joins the pool
  progress.finish(written_total);
  if (error) std::rethrow_exception(error);
  out->commit();
  return sum;
}

void merge_scan_files(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.empty()) throw InputError("--merge needs the shard files");
  check_output_path(output);
  std::optional<ScanHeader> first;
  std::vector<std::string> columns;
  std::map<int, std::string> shard_file;
  std::vector<std::pair<long, std::string>> rows;
  for (const auto& path : inputs) {
    const RowFile f = read_row_file(path);
    const ScanHeader h = ScanHeader::parse(f.header, path);
    if (!first) {
      first = h;
      columns = f.columns;
    } else if (const auto d = header_difference(h, *first, false)) {
      const std::string& ref = shard_file.begin()->second;
      throw InputError(fmt::format("'{}' belongs to another scan than '{}': '{}' in '{}', '{}' in '{}'",
                                   path, ref, d->first, path, d->second, ref));
    } else if (f.columns != columns) {
      throw InputError(fmt::format("'{}' has other columns than '{}'", path,
                                   shard_file.begin()->second));
    }
    if (!shard_file.emplace(h.shard.index, path).second)
      throw InputError(fmt::format("shard {} is given twice: '{}' and '{}'", h.shard.text(),
                                   shard_file[h.shard.index], path));
    if (f.truncated)
      throw InputError(fmt::format("'{}' ends in a truncated row: finish it with --resume", path));
    check_rows(f, h, path);
    const long total = static_cast<long>(h.lines) * h.line_length;
    for (const auto& r : f.rows) {
      const long i = row_index(r);
      if (i < 0 || i >= total || !h.shard.owns(static_cast<int>(i / h.line_length)))
        throw InputError(fmt::format("{}:{}: grid index {} is not one of shard {} of the {}x{} grid",
                                     path, r.line(), i, h.shard.text(), h.lines, h.line_length));
      rows.emplace_back(i, row_text(r));
    }
  }
  const int count = first->shard.count;
  for (int i = 1; i <= count; ++i)
    if (!shard_file.count(i))
      throw InputError(fmt::format("shard {}/{} is missing from the merge", i, count));
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].first != static_cast<long>(i)) {
      const bool missing = rows[i].first > static_cast<long>(i);
      throw InputError(fmt::format("the shards {}: grid index {} {}",
                                   missing ? "are incomplete" : "overlap",
                                   missing ? static_cast<long>(i) : rows[i].first,
                                   missing ? "is missing" : "appears twice"));
    }
  const long total = static_cast<long>(first->lines) * first->line_length;
  if (static_cast<long>(rows.size()) != total)
    throw InputError(fmt::format(
        "the shards are incomplete: {} of {} rows (finish them with --resume)", rows.size(), total));
  ScanHeader whole = *first;
  whole.shard = ShardSpec{};
  OutputFile out(output);
  out.stream() << whole.text() << '\n' << csv_record(columns) << '\n';
  for (const auto& r : rows) out.stream() << r.second << '\n';
  out.commit();
}

}  // namespace stsp
