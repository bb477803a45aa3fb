// The checks of `stsp robot`'s options: the ramp, the transient, the MSD
// lags and the Lyapunov interval against each other, and the outputs of one
// summary run against each other.
#include <cmath>
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"

namespace stsp::cli {

using namespace stsp::robot;

std::optional<ParameterRamp> ramp_of(const RobotOptions& o) {
  if (o.ramp_from.empty() != !o.ramp_time)
    throw InputError("--ramp-from and --ramp-time go together");
  if (o.ramp_from.empty()) return std::nullopt;
  const auto v = parse_double_list(o.ramp_from, "--ramp-from");
  if (v.size() != 2)
    throw InputError(fmt::format("--ramp-from '{}' has {} values, not 2 (w0,z0)", o.ramp_from,
                                 v.size()));
  ParameterRamp r;
  r.w0_from = v[0];
  r.z0_from = v[1];
  r.duration = *o.ramp_time;
  if (!(std::isfinite(r.duration) && r.duration > 0))
    throw InputError(fmt::format("--ramp-time {} s must be > 0", r.duration));
  r.validate();
  if (!(r.duration < o.t_end))
    throw InputError(fmt::format("--ramp-time {} s must be shorter than --t-end {} s", r.duration,
                                 o.t_end));
  return r;
}

// The transient defaults to a tenth of the run, after the ramp if there is
// one; the analysed window never includes the ramp.
double transient_of(const RobotOptions& o) {
  if (!(std::isfinite(o.t_end) && o.t_end > 0))
    throw InputError(fmt::format("--t-end {} must be > 0 s", o.t_end));
  const auto ramp = ramp_of(o);
  const double ramp_end = ramp ? ramp->duration : 0.0;
  const double transient = o.transient ? *o.transient : ramp_end + 0.1 * (o.t_end - ramp_end);
  if (!(std::isfinite(transient) && transient >= 0))
    throw InputError(fmt::format("--transient {} s must be >= 0", transient));
  if (!(transient < o.t_end))
    throw InputError(
        fmt::format("--transient {} s must be shorter than --t-end {} s", transient, o.t_end));
  if (transient < ramp_end)
    throw InputError(fmt::format("--transient {} s ends inside the ramp of {} s: the analysed "
                                 "window would include it",
                                 transient, ramp_end));
  return transient;
}

void msd_lags(const RobotOptions& o, double transient, double& tau_min, double& tau_max) {
  const double window = o.t_end - transient;
  tau_min = o.tau_min ? *o.tau_min : std::min(10.0, window / 40.0);
  tau_max = o.tau_max ? *o.tau_max : 0.25 * window;
  if (!(tau_min > 0 && tau_max > tau_min && tau_max <= 0.5 * window))
    throw InputError(fmt::format(
        "MSD lags --msd-tau-min {} s and --msd-tau-max {} s must satisfy 0 < min < max <= "
        "half the analysed window ({} s)",
        tau_min, tau_max, 0.5 * window));
}

RobotRunBasics basics_of(const RobotOptions& o) {
  RobotRunBasics b;
  b.transient = transient_of(o);
  b.environment = parse_environment(o.environment);
  b.format = o.output.resolve_format();
  return b;
}

MeasureOptions measure_options(const RobotOptions& o, double transient) {
  MeasureOptions mo;
  mo.transient = transient;
  mo.t_end = o.t_end;
  mo.sample = o.sample;
  (void)steps_in(o.sample, o.dt, "--sample");
  check_run_length(o.t_end, o.dt, o.sample, o.robots);
  msd_lags(o, transient, mo.tau_min, mo.tau_max);
  mo.ramp = ramp_of(o);
  mo.lyapunov = lyapunov_of(o);
  return mo;
}

std::optional<ClosedLoopLyapunovOptions> lyapunov_of(const RobotOptions& o) {
  if (!o.lyapunov) return std::nullopt;
  ClosedLoopLyapunovOptions lo;
  lo.interval = o.lyapunov_interval;
  lo.d0 = o.lyapunov_d0;
  lo.validate();
  (void)steps_in(o.lyapunov_interval, o.dt, "--lyapunov-interval");
  return lo;
}

void check_summary_options(const RobotOptions& o, std::size_t cases) {
  if (!o.series.empty() && cases != 1)
    throw InputError("--series writes the time series of one run: select a single preset");
  const bool stateful = !o.save_state.empty() || !o.load_state.empty();
  if (stateful && cases != 1)
    throw InputError("--save-state and --load-state hold the world of one run: select a single "
                     "preset");
  if (stateful && o.quick > 0)
    throw InputError("--quick-step draws on ODE's process-wide random generator, which a state "
                     "file cannot hold: use the direct solver (--quick-step 0) with "
                     "--save-state or --load-state");
  if (o.lyapunov && o.quick > 0)
    throw InputError("--lyapunov needs the direct solver: --quick-step reorders constraints "
                     "with ODE's process-wide random generator, which the two copies would share");
  const auto is_stdout = [](const std::string& p) { return p.empty() || p == "-"; };
  if (o.series == "-" && is_stdout(o.output.output))
    throw InputError("--series - and the summary would both go to stdout: give --output FILE");
  if (o.save_state == "-" || (!o.save_state.empty() && o.save_state == o.output.output))
    throw InputError("--save-state needs a file of its own");
}

}  // namespace stsp::cli
