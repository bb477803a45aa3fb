#pragma once
// The machinery of parameter scans, independent of what is computed at a
// grid point: a 2-D grid walked line by line (a line is the unit of work, so
// continuation along it stays sequential and deterministic), a thread pool,
// an append-only CSV row file that can be resumed after an interruption,
// shards for job arrays, and the merge of shard files.
//
// Row file:
//   # stsp-scan v2; shard i/n; grid LxM; precision P; text columns c,d,...;
//     stsp <version>; <definition>                        (one line)
//   index,<columns...>
//   <rows in increasing index, one per grid point of the shard>
// The header holds everything that determines the rows: the grid, the
// digits, which columns are text (the others hold a number or nothing), the
// toolkit version and the caller's definition (parameters, axes, options).
// Resuming and merging refuse a file whose header differs from the run's (or
// the other shards') in anything but the shard, and check every row: its
// field count, its index, and that each field of a number column parses.
// Grid index = line * line_length + position; line l belongs to shard i of n
// when l % n == i - 1. Rows are text, formatted once, so a merged file equals
// the file of an unsharded run byte for byte.
#include <functional>
#include <string>
#include <vector>

#include "stsp/io/table.hpp"

namespace stsp {

struct ScanAxis {
  std::string name;
  double lo = 0, hi = 0;
  int count = 1;
  double value(int k) const;  // lo + (hi - lo) k / (count - 1); lo when count == 1
  // "lo:hi:count" or a single value; throws InputError naming `name`.
  static ScanAxis parse(const std::string& name, const std::string& spec);
  std::string spec() const;  // canonical "lo:hi:count" (round-trips exactly)
};

struct ShardSpec {
  int index = 1, count = 1;  // 1-based
  static ShardSpec parse(const std::string& spec);  // "i/n"
  std::string text() const;
  bool owns(int line) const { return line % count == index - 1; }
};

struct ScanRun {
  std::string definition;            // everything that determines the rows
  std::vector<std::string> columns;  // without "index"
  std::vector<std::string> text_columns;  // those of `columns` that hold text
  int lines = 1, line_length = 1;
  ShardSpec shard;
  int threads = 1;
  int precision = 10;
  std::string path;                  // "" or "-": standard output (no resume)
  bool resume = false;
  bool progress = false;             // a progress bar on stderr
};

// Computes the rows of one line (line_length rows of columns.size() cells).
// Called concurrently from several threads for different lines; must not
// share mutable state between calls and must not throw for per-point
// numerical failures (it records them in the row instead).
using ScanLineFunction = std::function<std::vector<std::vector<Cell>>(int line)>;

struct ScanSummary {
  long rows_written = 0, rows_skipped = 0;  // skipped: already in the file (resume)
  int lines_computed = 0;
};

// Runs the scan. Without `resume` an existing file is an InputError; with it
// the file's header must match and its rows be valid, complete rows are kept,
// a truncated last line is dropped and the scan continues after the last
// complete row.
ScanSummary run_scan(const ScanRun& run, const ScanLineFunction& line_fn);

// Merges the files of all n shards of one scan into the file an unsharded
// run writes (shard 1/1). Throws InputError, naming the file and line, if the
// headers differ in anything but the shard, a row is invalid or not the
// shard's, a shard is missing, repeated or incomplete.
void merge_scan_files(const std::vector<std::string>& inputs, const std::string& output);

// Reads the text of a row file as --resume and --merge do: the header, the
// column line and every row are checked (field count, index, numbers); a
// truncated last line is allowed. Returns the number of complete rows; throws
// InputError naming `source` and the line.
long check_scan_file(const std::string& text, const std::string& source);

}  // namespace stsp
