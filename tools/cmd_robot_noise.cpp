// `stsp robot --noise-ramp lo:hi:N --hold S`: the run of --t-end (from the
// default start, --load-state, --ramp-from as usual) is level 0; then sigma
// takes the N values in turn, each held S s with the complete state carried
// over and the mode classified over the second half of the hold. The ramp's
// noise is the stream of --seed from level 1 on, whatever the start's
// generator was, so seeds differ even from one saved state.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/robot/noise_ramp.hpp"
#include "stsp/robot/state.hpp"
#include "stsp/scan/engine.hpp"

namespace stsp::cli {

using namespace stsp::robot;

void run_robot_noise_ramp(const RobotOptions& o, std::vector<ModelCase>& cases) {
  const double transient = transient_of(o);
  const Format f = o.output.resolve_format();
  if (cases.size() != 1)
    throw InputError("--noise-ramp continues the state of one run: select a single preset");
  if (!o.series.empty() || !o.save_state.empty() || o.compare || o.starts > 0)
    throw InputError("--noise-ramp does not combine with --series, --save-state, --compare or "
                     "--starts");
  if (o.robots != 1) throw InputError("--noise-ramp follows one robot: use --robots 1");
  if (o.quick > 0)
    throw InputError("--noise-ramp carries the state over: use the direct solver (--quick-step 0)");
  const ScanAxis sig = ScanAxis::parse("noise-ramp", o.noise_ramp);
  if (!(sig.lo >= 0 && sig.hi >= 0 && std::isfinite(sig.lo) && std::isfinite(sig.hi)))
    throw InputError(fmt::format("--noise-ramp {}: sigma must be >= 0", o.noise_ramp));
  if (!(std::isfinite(o.hold) && o.hold > 0))
    throw InputError(fmt::format("--hold {} s must be > 0", o.hold));
  const EnvironmentKind env = parse_environment(o.environment);
  const auto& c = cases.front();
  const WorldConfig config = world_config(o, c.params, env);
  NoiseRampOptions ro;
  ro.start.settle = transient;
  ro.start.measure = o.t_end - transient;
  ro.start.sample = o.sample;
  msd_lags(o, transient, ro.start.tau_min, ro.start.tau_max);
  ro.start.ramp = ramp_of(o);
  ro.start.validate(config.dt);
  ro.level.settle = 0.5 * o.hold;
  ro.level.measure = 0.5 * o.hold;
  ro.level.sample = o.sample;
  try {
    ro.level.validate(config.dt);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--hold {} s: {}", o.hold, e.what()));
  }
  // Both copies of the world draw the same noise: the exponent is that of
  // the noisy loop's common-noise dynamics (negative or zero for a mode that
  // noise only shakes, positive for chaos), measured at every level.
  ro.start.lyapunov = ro.level.lyapunov = lyapunov_of(o);
  for (int k = 0; k < sig.count; ++k) ro.sigmas.push_back(sig.value(k));
  std::optional<WorldSnapshot> loaded;
  if (!o.load_state.empty()) {
    World w(config);
    load_state(w, o.load_state);
    loaded = w.snapshot();
  }
  OutputFile out(o.output.output);
  TableWriter w(out.stream(), f, report::noise_level_columns(), o.output.precision);
  const NoiseRampResult r = noise_ramp(config, loaded ? &*loaded : nullptr, ro);
  for (const auto& row : report::noise_ramp_records(c.label, o.seed, r))
    w.row(report::cells_in_order(row, w.columns()));
  w.finish();
  out.commit();
  std::fprintf(stderr, "%s\n", report::noise_ramp_summary(c.label, o.seed, r).c_str());
}

}  // namespace stsp::cli
