// `stsp robot-scan`: the robot's phase diagram on a (w0, z0) grid by
// adiabatic continuation: every line of constant w0 walked along z0, each
// point from its neighbour's final world, on the scan engine of `stsp scan`
// (threads, shards, --resume, --merge, the row file).
#include <fmt/format.h>

#include <cstdio>

#include "robot_scan_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/continuation.hpp"

namespace stsp::cli {

namespace {

using namespace stsp::robot;

void run_robot_scan(const RobotScanCliOptions& o, const Invocation& inv) {
  if (merge_if_asked(o.file)) return;
  const RobotScan scan = robot_scan_of(o);
  const RobotScanOptions& so = scan.options();

  ScanRun run;
  run.definition = scan.definition();
  run.columns = report::robot_scan_columns(so.direction, o.lyapunov);
  run.text_columns = report::robot_scan_text_columns(so.direction);
  run.lines = scan.lines();
  run.line_length = scan.line_length();
  report::Metadata meta{inv.command_line, {}};
  const auto columns = run.columns;
  const auto direction = so.direction;
  const bool lyap = o.lyapunov;
  run_scan_file(o.file, std::move(run), [&](int l) {
    std::vector<std::vector<Cell>> rows;
    for (const auto& pt : scan.line(l))
      rows.push_back(report::cells_in_order(report::robot_scan_record(pt, direction, lyap),
                                            columns));
    return rows;
  }, meta);
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
}

}  // namespace

void register_robot_scan(CLI::App& root, const Invocation& inv) {
  auto o = std::make_shared<RobotScanCliOptions>();
  auto* sub = root.add_subcommand(
      "robot-scan",
      "the robot's phase diagram on a (w0, z0) grid by adiabatic continuation along z0 (CSV rows, "
      "resumable)");
  add_robot_scan_options(*sub, *o);
  sub->callback([o, &inv] { run_robot_scan(*o, inv); });
}

}  // namespace stsp::cli
