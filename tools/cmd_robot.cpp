// `stsp robot`: the closed loop, sphere robots on ODE driven by the STSP
// network. A summary row per preset and robot (distance, speed, bounding box,
// MSD exponent, weight period, the embodied mode with its evidence and,
// with --lyapunov, the closed loop's largest Lyapunov exponent), optionally
// the time series of one run and its saved state; the other modes (--starts,
// --noise-ramp, --compare) are in cmd_robot_modes.cpp.
#include <cstdio>
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/state.hpp"

namespace stsp::cli {

namespace {

using namespace stsp::robot;

void run_summary(const RobotOptions& o, std::vector<ModelCase>& cases) {
  const auto [transient, env, f] = basics_of(o);
  check_summary_options(o, cases.size());
  // Every configuration is checked before anything runs or is written.
  std::vector<WorldConfig> configs;
  for (const auto& c : cases) configs.push_back(world_config(o, c.params, env));
  MeasureOptions mo = measure_options(o, transient);
  mo.every_robot = true;
  // A loaded state is read before any output exists.
  std::optional<World> loaded;
  if (!o.load_state.empty()) {
    loaded.emplace(configs.front());
    load_state(*loaded, o.load_state);
  }
  std::optional<OutputFile> series_file;
  std::optional<TableWriter> series;
  if (!o.series.empty()) {
    series.emplace(series_file.emplace(o.series).stream(), f, report::robot_sample_columns(),
                   o.output.precision);
    mo.series_interval = o.sample;
    mo.on_sample = [&](const World& wd) {
      for (int i = 0; i < wd.robot_count(); ++i)
        series->row(report::cells_in_order(report::robot_sample_record(wd, i), series->columns()));
    };
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::robot_summary_columns(), o.output.precision);
  std::optional<OutputFile> state_file;
  int failed = 0;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                o.environment, o.actuator};
    World world = loaded ? std::move(*loaded) : World(configs[ci]);
    ProgressLine progress(o.progress.enabled(), "robot " + c.label);
    mo.progress = progress.callback();
    MeasuredRun m;
    try {
      m = measure_run(world, configs[ci], mo);
    } catch (const NumericalError& e) {
      // A single run fails as a whole, nothing written; of several, the
      // failed one is a row and the status says that one failed.
      if (series || !o.save_state.empty() || !o.load_state.empty() || cases.size() == 1) throw;
      w.row(report::cells_in_order(report::robot_failure_record(id, e.what()), w.columns()));
      ++failed;
      continue;
    }
    for (std::size_t r = 0; r < m.modes.size(); ++r) {
      if (o.explain)
        std::fprintf(stderr, "%s robot %zu: %s: %s\n", c.label.c_str(), r + 1,
                     mode_name(m.modes[r].mode).c_str(), m.modes[r].reason.c_str());
      w.row(report::cells_in_order(
          report::robot_summary_record(id, static_cast<int>(r + 1), m.summaries[r], m.record,
                                       world.solver_messages(), m.modes[r],
                                       m.lyapunov ? &*m.lyapunov : nullptr),
          w.columns()));
    }
    if (!o.save_state.empty()) state_file.emplace(o.save_state).stream() << state_json(world);
  }
  w.finish();
  if (series) {
    series->finish();
    series_file->commit();
  }
  if (state_file) state_file->commit();
  out.commit();
  // The rule after the results: a failure stays one line.
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
  if (failed)
    throw NumericalError(fmt::format("{} of {} runs failed; see the status column", failed,
                                     cases.size()));
}

}  // namespace

void register_robot(CLI::App& root, const Invocation& /*inv*/) {
  auto o = std::make_shared<RobotOptions>();
  auto* sub = root.add_subcommand(
      "robot", "the closed loop: sphere robots on ODE driven by the STSP network");
  add_robot_options(*sub, *o);
  sub->callback([o] {
    auto cases = o->model.resolve(true);
    if (o->model.model != "stsp")
      throw InputError(fmt::format("the robot is driven by the stsp model, not '{}'",
                                   o->model.model));
    if (o->starts < 0) throw InputError(fmt::format("--starts {} must be >= 1", o->starts));
    if (o->threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", o->threads));
    if (!o->noise_ramp.empty()) run_robot_noise_ramp(*o, cases);
    else if (o->compare) run_robot_compare(*o, cases);
    else if (o->starts > 0) run_robot_starts(*o, cases);
    else run_summary(*o, cases);
  });
}

}  // namespace stsp::cli
