#include "stsp/robot/measure.hpp"

#include <cmath>
#include <memory>

namespace stsp::robot {

MeasuredRun measure_run(World& world, const WorldConfig& config, const MeasureOptions& o) {
  const double t0 = world.time();
  RunOptions ro;
  ro.track_interval = o.sample;
  ro.sample_interval = o.series_interval;
  ro.on_sample = o.on_sample;
  ro.progress = o.progress;
  if (o.ramp) {
    ro.ramp = *o.ramp;
    ro.ramp->start += t0;
  }
  std::unique_ptr<ClosedLoopLyapunov> tracker;
  if (o.lyapunov) {
    auto lo = *o.lyapunov;
    lo.start = t0 + o.transient;
    tracker = std::make_unique<ClosedLoopLyapunov>(world, lo);
    ro.after_step = [&](const World& w) { tracker->after_step(w); };
  }
  MeasuredRun m;
  m.record = run(world, t0 + o.t_end, ro);
  if (tracker) m.lyapunov = tracker->result();
  const std::size_t robots = o.every_robot ? m.record.tracks.size() : 1;
  for (std::size_t r = 0; r < robots; ++r) {
    const auto& tr = m.record.tracks[r];
    m.summaries.push_back(summarise(tr, t0 + o.transient, o.tau_min, o.tau_max));
    ModeContext ctx = mode_context(config, static_cast<int>(r));
    // An estimate without an error bar is no evidence for the classifier.
    if (m.lyapunov && std::isfinite(m.lyapunov->standard_error)) {
      ctx.lyapunov = m.lyapunov->exponent;
      ctx.lyapunov_se = m.lyapunov->standard_error;
    }
    m.modes.push_back(classify_mode(tr, t0 + o.transient, ctx));
  }
  return m;
}

}  // namespace stsp::robot
