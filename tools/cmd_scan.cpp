// `stsp scan`: the phase diagram of the isolated network on a (w0, z0) grid,
// threaded, resumable, shardable; `stsp scan --merge` joins shard files.
#include <fmt/format.h>
#include <unistd.h>

#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/scan/phase_scan.hpp"
#include "stsp/scan/engine.hpp"
#include "stsp/report/scan.hpp"

namespace stsp::cli {

namespace {

struct ScanCliOptions {
  std::string w0 = "150:300:16", z0 = "0:800:17";
  std::string along = "z0";
  std::optional<double> umax;
  std::vector<std::string> set;
  int neurons = 3;
  bool static_synapses = false;
  std::string mode = "continuation";
  int threads = 0;
  std::string shard = "1/1";
  bool resume = false;
  std::vector<std::string> merge;
  std::string output;
  int precision = 10;
  int starts = 1;
  double lyapunov_duration = 200.0;
  std::uint64_t seed = 1;
  double t_max = 300.0;
  std::string progress = "auto";
};

void run_scan_command(const ScanCliOptions& o) {
  if (!o.merge.empty()) {
    merge_scan_files(o.merge, o.output);
    return;
  }
  if (o.along != "z0" && o.along != "w0")
    throw InputError(fmt::format("--along '{}' must be w0 or z0", o.along));
  if (o.precision < 1 || o.precision > 17)
    throw InputError(fmt::format("--precision {} must lie in 1..17", o.precision));
  StspParameters base;
  base.n = o.neurons;
  base.static_synapses = o.static_synapses;
  if (o.umax) base.set("umax", *o.umax);
  for (const auto& [name, v] : parse_sets(o.set)) {
    if (name == "w0" || name == "z0")
      throw InputError(fmt::format("--set {}: {} is a scan axis, use --{}", name, name, name));
    base.set(name, v);
  }
  base.validate();
  const ScanAxis w0 = ScanAxis::parse("w0", o.w0), z0 = ScanAxis::parse("z0", o.z0);
  PhaseScanOptions po;
  po.mode = o.mode;
  po.starts = o.starts;
  po.seed = o.seed;
  po.lyapunov_duration = o.lyapunov_duration;
  po.orbit.transient.t_max = o.t_max;
  const PhaseScan scan = o.along == "z0" ? PhaseScan(base, w0, z0, po) : PhaseScan(base, z0, w0, po);

  if (o.threads < 0) throw InputError(fmt::format("--threads {} must be >= 0 (0: all cores)", o.threads));
  ScanRun run;
  run.definition = scan.definition();
  run.columns = report::phase_scan_columns(scan);
  run.text_columns = report::phase_scan_text_columns();
  run.lines = scan.lines();
  run.line_length = scan.line_length();
  run.shard = ShardSpec::parse(o.shard);
  run.threads = o.threads > 0 ? o.threads
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  run.precision = o.precision;
  run.path = o.output;
  run.resume = o.resume;
  if (o.progress == "auto") run.progress = ::isatty(STDERR_FILENO) != 0;
  else if (o.progress == "always") run.progress = true;
  else if (o.progress != "never")
    throw InputError(fmt::format("--progress '{}' must be auto, always or never", o.progress));
  run_scan(run, [&scan, &run](int l) {
    std::vector<std::vector<Cell>> rows;
    for (const auto& p : scan.line(l))
      rows.push_back(report::cells_in_order(report::phase_point_record(scan, p), run.columns));
    return rows;
  });
}

}  // namespace

void register_scan(CLI::App& root, const Invocation& /*inv*/) {
  auto opts = std::make_shared<ScanCliOptions>();
  auto* sub = root.add_subcommand(
      "scan", "phase diagram of the isolated network on a (w0, z0) grid (CSV rows, resumable)");
  sub->add_option("--w0", opts->w0, "w0 grid lo:hi:count (or one value)")->capture_default_str();
  sub->add_option("--z0", opts->z0, "z0 grid lo:hi:count (or one value)")->capture_default_str();
  sub->add_option("--along", opts->along,
                  "axis the continuation runs along (grid lines are the other one)")
      ->capture_default_str();
  sub->add_option("--umax", opts->umax, "maximal Ca level U_max (default 1)");
  sub->add_option("--set", opts->set, "name=value for another STSP parameter (repeatable)");
  sub->add_option("--neurons", opts->neurons, "number of neurons")->capture_default_str();
  sub->add_flag("--static-synapses", opts->static_synapses, "static synapses: u phi = 1");
  sub->add_option("--mode", opts->mode,
                  "continuation (each point from its neighbour, the paper's method) or "
                  "independent (every point from the default start and --starts - 1 random ones)")
      ->capture_default_str();
  sub->add_option("--starts", opts->starts, "starts per point in independent mode")
      ->capture_default_str();
  add_seed_option(*sub, opts->seed, "the random starts and kicks");
  sub->add_option("--lyapunov-duration", opts->lyapunov_duration,
                  "averaging time [s] of the Lyapunov spectrum that classifies points with no "
                  "periodic return as torus or chaos (0: off)")
      ->capture_default_str();
  sub->add_option("--t-max", opts->t_max, "longest transient per point [s]")->capture_default_str();
  sub->add_option("--threads", opts->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  sub->add_option("--shard", opts->shard, "compute shard i of n (grid lines l with l % n == i-1)")
      ->capture_default_str();
  sub->add_flag("--resume", opts->resume, "continue an interrupted scan in the --output file");
  sub->add_option("--merge", opts->merge, "merge these shard files into --output and exit")
      ->expected(1, -1);
  sub->add_option("--output,-o", opts->output, "row file (default: standard output)");
  sub->add_option("--precision", opts->precision, "significant digits")->capture_default_str();
  sub->add_option("--progress", opts->progress, "progress bar on stderr: auto (if a terminal), "
                                                "always, never")
      ->capture_default_str();
  sub->callback([opts] { run_scan_command(*opts); });
}

}  // namespace stsp::cli
