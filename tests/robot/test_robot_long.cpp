// Long runs of the closed loop (CTest label "long"): the Lyapunov exponent
// at two steps over 600 s, and the coexisting modes that slow ramps reach.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/model/presets.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/summary.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

WorldConfig loop(const std::string& name) {
  WorldConfig c;
  c.robots.front().network = select_presets(load_presets(), name).front().apply();
  return c;
}

ClosedLoopLyapunovResult exponent(const WorldConfig& c, double transient, double t_end) {
  World w(c);
  ClosedLoopLyapunovOptions o;
  o.start = transient;
  ClosedLoopLyapunov lyap(w, o);
  RunOptions ro;
  ro.after_step = [&](const World& x) { lyap.after_step(x); };
  run(w, t_end, ro);
  return lyap.result();
}

}  // namespace

// The paper: the chaos survives a smaller step. Both chaotic sets from the
// default start, at the default step and at half of it, over 600 s.
TEST(ClosedLoopLyapunovLong, ChaosSurvivesHalfTheStep) {
  for (const char* name : {"chaos-U1b", "chaos-U4"}) {
    std::array<ClosedLoopLyapunovResult, 2> r;
    for (int half = 0; half < 2; ++half) {
      auto c = loop(name);
      c.dt = half ? 0.0005 : 0.001;
      r[static_cast<std::size_t>(half)] = exponent(c, 60, 660);
      SCOPED_TRACE(std::string(name) + (half ? " dt/2" : " dt"));
      const auto& x = r[static_cast<std::size_t>(half)];
      EXPECT_GT(x.exponent, 3 * x.standard_error) << x.exponent << " ± " << x.standard_error;
    }
    // The two steps agree within their errors.
    EXPECT_LT(std::abs(r[0].exponent - r[1].exponent),
              3 * std::hypot(r[0].standard_error, r[1].standard_error))
        << name << ": " << r[0].exponent << " vs " << r[1].exponent;
  }
}

TEST(ClosedLoopLyapunovLong, C1AgreesAtHalfTheStep) {
  auto c = loop("C1");
  c.dt = 0.0005;
  const auto r = exponent(c, 20, 140);
  EXPECT_LT(std::abs(r.exponent), 3 * r.standard_error) << r.exponent << " ± " << r.standard_error;
}
