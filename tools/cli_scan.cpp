#include "cli_scan.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "stsp/core/error.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/io/output_file.hpp"
#include "stsp/report/vocabulary.hpp"

namespace stsp::cli {

void ScanFileOptions::add_to(CLI::App& app) {
  output.add_to(app, "csv");
  progress.add_to(app);
  app.add_option("--threads", threads, "worker threads (0: all cores); rows do not depend on it")
      ->capture_default_str();
  app.add_option("--shard", shard, "compute shard i of n (grid lines l with l % n == i-1)")
      ->capture_default_str();
  app.add_flag("--resume", resume, "continue an interrupted scan in the --output file");
  app.add_option("--merge", merge, "merge these shard files into --output and exit")
      ->expected(1, -1);
}

bool merge_if_asked(const ScanFileOptions& o) {
  if (o.merge.empty()) return false;
  merge_scan_files(o.merge, o.output.output);
  return true;
}

namespace {

// A row file's cell as a typed cell: text columns stay text, a whole number
// is an integer, anything else a number.
Cell typed(const std::string& text, bool is_text) {
  if (text.empty()) return Cell();
  if (is_text) return text;
  if (text.find_first_not_of("-0123456789") == std::string::npos) return std::int64_t{std::stoll(text)};
  return std::strtod(text.c_str(), nullptr);
}

void render(const std::string& rows_file, const ScanRun& run, const OutputOptions& o,
            OutputFile& out, const report::Metadata& meta) {
  const auto table = CsvTable::read(rows_file);
  report::ReportWriter w(out.stream(), o.resolve_format(), table.columns(), o.precision, meta);
  const auto& cols = table.columns();
  for (const auto& row : table.rows()) {
    report::Record r;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const bool text = std::find(run.text_columns.begin(), run.text_columns.end(), cols[c]) !=
                        run.text_columns.end();
      // Columns outside the vocabulary are the axes, named after their parameters.
      if (report::find_column(cols[c])) r.set(cols[c], typed(row.text(c), text));
      else r.set_var("{parameter}", cols[c], typed(row.text(c), text));
    }
    w.write(r);
  }
  w.finish();
  out.commit();
}

}  // namespace

void run_scan_file(const ScanFileOptions& o, ScanRun run, const ScanLineFunction& line_fn,
                   const report::Metadata& meta) {
  if (o.threads < 0)
    throw InputError(fmt::format("--threads {} must be >= 0 (0: all cores)", o.threads));
  const Format f = o.output.resolve_format();
  run.shard = ShardSpec::parse(o.shard);
  run.threads = o.threads > 0 ? o.threads
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  run.precision = o.output.precision;
  run.progress = o.progress.enabled();
  if (f == Format::Csv) {
    run.path = o.output.output;
    run.resume = o.resume;
    run_scan(run, line_fn);
    return;
  }
  if (o.resume || run.shard.count != 1)
    throw InputError(fmt::format("--format {} renders a whole scan: --resume and --shard need the "
                                 "csv row file",
                                 format_name(f)));
  OutputFile out(o.output.output);  // checked before the work
  const auto rows_file = std::filesystem::temp_directory_path() /
                         fmt::format("stsp-scan-rows-{}.csv", ::getpid());
  std::filesystem::remove(rows_file);
  run.path = rows_file.string();
  try {
    run_scan(run, line_fn);
    render(rows_file.string(), run, o.output, out, meta);
  } catch (...) {
    std::filesystem::remove(rows_file);
    throw;
  }
  std::filesystem::remove(rows_file);
}

}  // namespace stsp::cli
