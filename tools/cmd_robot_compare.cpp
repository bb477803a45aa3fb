// `stsp robot --compare`: the isolated network next to the robot suspended in
// air and on the ground, periods and waveforms, one row per system and set.
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/pipeline/compare.hpp"
#include "stsp/report/robot.hpp"

namespace stsp::cli {

using namespace stsp::robot;

void run_robot_compare(const RobotOptions& o, std::vector<ModelCase>& cases) {
  const double transient = transient_of(o);
  const Format f = o.output.resolve_format();
  if (!o.series.empty()) throw InputError("--series does not apply to --compare");
  if (!o.save_state.empty() || !o.load_state.empty())
    throw InputError("--save-state and --load-state do not apply to --compare");
  (void)steps_in(o.sample, o.dt, "--sample");
  check_run_length(o.t_end, o.dt, o.sample, o.robots);
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::comparison_columns(), o.output.precision);
  int failed = 0;
  RobotOptions single = o;
  single.robots = 1;
  for (const auto& c : cases) {
    const auto cmp = compare_embodiment(c.params, world_config(single, c.params, EnvironmentKind::Air),
                                        world_config(single, c.params, EnvironmentKind::Open),
                                        transient, o.t_end, o.sample);
    failed += cmp.failed;
    for (const auto& row : report::comparison_rows(c.label, cmp)) w.row(row);
  }
  w.finish();
  out.commit();
  if (failed)
    throw NumericalError(fmt::format("{} of {} robot runs failed; see the status column", failed,
                                     2 * cases.size()));
}

}  // namespace stsp::cli
