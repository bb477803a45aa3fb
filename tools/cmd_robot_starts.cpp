// `stsp robot --starts K`: one row per distinct embodied mode reached from K
// seeded starts of the network state and heading.
#include <algorithm>
#include <cstdio>
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/starts.hpp"

namespace stsp::cli {

using namespace stsp::robot;

void run_robot_starts(const RobotOptions& o, std::vector<ModelCase>& cases) {
  const auto [transient, env, f] = basics_of(o);
  if (!o.series.empty() || !o.save_state.empty() || !o.load_state.empty())
    throw InputError("--starts runs many worlds: --series, --save-state and --load-state take one");
  if (o.robots != 1) throw InputError("--starts varies the start of one robot: use --robots 1");
  if (!o.x0.empty() || !o.heading.empty())
    throw InputError("--starts draws the network start and heading: no --x0 or --heading");
  if (o.lyapunov && o.quick > 0)
    throw InputError("--lyapunov needs the direct solver (--quick-step 0)");
  SurveyOptions so;
  static_cast<MeasureOptions&>(so) = measure_options(o, transient);
  so.threads = o.threads;
  std::vector<WorldConfig> configs;
  std::vector<std::vector<RobotStart>> starts;
  for (const auto& c : cases) {
    configs.push_back(world_config(o, c.params, env));
    starts.push_back(random_robot_starts(c.params, o.starts, o.seed));
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::robot_mode_group_columns(), o.output.precision);
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                o.environment, o.actuator};
    const auto runs = survey_starts(configs[ci], starts[ci], so);
    const auto groups = distinct_modes(runs);
    const int failed = static_cast<int>(std::count_if(
        runs.begin(), runs.end(), [](const SurveyRun& r) { return !r.failure.empty(); }));
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto& r = runs[groups[g].example];
      w.row(report::cells_in_order(
          report::robot_mode_group_record(id, static_cast<int>(g + 1),
                                          static_cast<int>(groups[g].example + 1), r,
                                          groups[g].count, o.starts, failed),
          w.columns()));
      if (o.explain)
        std::fprintf(stderr, "%s mode %zu (start %zu): %s\n", c.label.c_str(), g + 1,
                     groups[g].example + 1, r.mode.reason.c_str());
    }
    if (groups.empty())
      w.row(report::cells_in_order(report::robot_survey_failure_record(id, o.starts, failed),
                                   w.columns()));
  }
  w.finish();
  out.commit();
  std::fprintf(stderr, "%s\n", mode_rule().c_str());
}

}  // namespace stsp::cli
