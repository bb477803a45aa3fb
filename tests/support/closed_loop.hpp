#pragma once
// The closed loop at a preset and its largest Lyapunov exponent, shared by
// the robot's default and long tests.
#include <string>

#include "stsp/model/presets.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp_test {

// One robot on open ground driven by the network at the named preset.
inline stsp::robot::WorldConfig loop(const std::string& preset) {
  stsp::robot::WorldConfig c;
  c.robots.front().network =
      stsp::select_presets(stsp::load_presets(), preset).front().apply();
  return c;
}

// The exponent measured from `transient` to t_end.
inline stsp::robot::ClosedLoopLyapunovResult exponent(const stsp::robot::WorldConfig& c,
                                                      double transient, double t_end) {
  stsp::robot::World w(c);
  stsp::robot::ClosedLoopLyapunovOptions o;
  o.start = transient;
  stsp::robot::ClosedLoopLyapunov lyap(w, o);
  stsp::robot::RunOptions ro;
  ro.after_step = [&](const stsp::robot::World& x) { lyap.after_step(x); };
  stsp::robot::run(w, t_end, ro);
  return lyap.result();
}

}  // namespace stsp_test
