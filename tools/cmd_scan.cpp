// `stsp scan`: the phase diagram of the isolated network on a (w0, z0) grid,
// threaded, resumable, shardable; `stsp scan --merge` joins shard files.
#include <fmt/format.h>

#include <iostream>

#include "cli_scan.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"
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
  int starts = 1;
  double lyapunov_duration = 200.0;
  std::uint64_t seed = 1;
  double t_max = 300.0;
  ScanFileOptions file;
};

void run_scan_command(const ScanCliOptions& o, const Invocation& inv) {
  if (merge_if_asked(o.file)) return;
  if (o.along != "z0" && o.along != "w0")
    throw InputError(fmt::format("--along '{}' must be w0 or z0", o.along));
  StspParameters base;
  base.n = o.neurons;
  base.static_synapses = o.static_synapses;
  if (o.umax) base.set("umax", *o.umax);
  for (const auto& [name, v] : parse_assignments(o.set, "--set")) {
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

  ScanRun run;
  run.definition = scan.definition();
  run.columns = report::phase_scan_columns(scan);
  run.text_columns = report::phase_scan_text_columns();
  run.lines = scan.lines();
  run.line_length = scan.line_length();
  report::Metadata meta{inv.command_line, {}};
  const auto columns = run.columns;
  run_scan_file(o.file, std::move(run), [&scan, &columns](int l) {
    std::vector<std::vector<Cell>> rows;
    for (const auto& p : scan.line(l))
      rows.push_back(report::cells_in_order(report::phase_point_record(scan, p), columns));
    return rows;
  }, meta);
}

}  // namespace

void register_scan(CLI::App& root, const Invocation& inv) {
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
  opts->file.add_to(*sub);
  sub->callback([opts, &inv] { run_scan_command(*opts, inv); });
}

}  // namespace stsp::cli
