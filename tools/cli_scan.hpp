#pragma once
// What every scan command shares (stsp scan, and any other grid on the scan
// engine): threads, shards, --resume, --merge, the row file and its format.
// The row file is the engine's CSV (resumable, mergeable); --format table or
// json renders the finished rows instead.
#include "cli_common.hpp"
#include "stsp/scan/engine.hpp"

namespace stsp::cli {

struct ScanFileOptions {
  int threads = 0;  // 0: all cores
  std::string shard = "1/1";
  bool resume = false;
  std::vector<std::string> merge;
  OutputOptions output;  // --format csv (default), table, json; -o; --precision
  ProgressOptions progress;
  void add_to(CLI::App& app);
};

// --merge joins shard files and returns true; otherwise false.
bool merge_if_asked(const ScanFileOptions& o);

// Fills the run's file options (threads, shard, path, precision, resume,
// progress) and runs it; with --format table|json the rows go to a temporary
// row file first and are rendered at the end.
void run_scan_file(const ScanFileOptions& o, ScanRun run, const ScanLineFunction& line_fn,
                   const report::Metadata& meta);

}  // namespace stsp::cli
