// The closed loop's largest Lyapunov exponent: zero on the C1 cycle (on the
// ground and in air), negative at rest, positive for the chaotic sets at two
// steps; the symmetry reduction of the separation.
#include <gtest/gtest.h>

#include <cmath>

#include "stsp/core/error.hpp"
#include "closed_loop.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/robot/lyapunov.hpp"
#include "stsp/robot/summary.hpp"

using namespace stsp;
using namespace stsp::robot;
using stsp_test::exponent;
using stsp_test::loop;

namespace {

WorldConfig suspended(WorldConfig c) {
  c.layout = open_layout(false);
  c.gravity = 0.0;
  return c;
}

void advance(World& w, double t) {
  while (w.time() < t - 1e-12) w.step();
}

}  // namespace

// A robot moved in the plane and turned by a quarter turn (which maps ODE's
// friction pyramid onto itself) is the same state up to the ground's
// symmetry: the reduced distance is round-off, the plain one is not.
TEST(ClosedLoopLyapunov, TheGroundsSymmetriesAreNotSeparation) {
  auto c = loop("C1");
  World a(c);
  c.robots.front().heading = 0.5 * M_PI;
  c.robots.front().start = std::array<double, 2>{2.0, -1.0};
  World b(c);
  advance(a, 3.0);
  advance(b, 3.0);
  EXPECT_EQ(symmetry_reduction(c), SymmetryReduction::GroundPlane);
  const auto sa = a.snapshot(), sb = b.snapshot();
  EXPECT_LT(snapshot_distance(c, sa, sb, SymmetryReduction::GroundPlane), 1e-6);
  EXPECT_GT(snapshot_distance(c, sa, sb, SymmetryReduction::None), 1.0);
  EXPECT_LT(snapshot_distance(c, sa, sa, SymmetryReduction::None), 1e-12);
  // In air a turn about the vertical is one too.
  auto air = suspended(loop("C1"));
  World e(air);
  air.robots.front().heading = 1.1;
  air.robots.front().start = std::array<double, 2>{-3.0, 0.5};
  World f(air);
  advance(e, 3.0);
  advance(f, 3.0);
  EXPECT_LT(snapshot_distance(air, e.snapshot(), f.snapshot(), SymmetryReduction::Free), 1e-6);
  EXPECT_GT(snapshot_distance(air, e.snapshot(), f.snapshot(), SymmetryReduction::None), 1.0);
  // Nothing to reduce with walls, two robots, or gravity without ground.
  auto arena = c;
  arena.layout = arena_layout(6, 6, 0, 1);
  EXPECT_EQ(symmetry_reduction(arena), SymmetryReduction::None);
  EXPECT_EQ(symmetry_reduction(suspended(c)), SymmetryReduction::Free);
  auto falling = suspended(c);
  falling.gravity = -9.81;
  EXPECT_EQ(symmetry_reduction(falling), SymmetryReduction::None);
}

TEST(ClosedLoopLyapunov, C1CycleHasAZeroExponentOnTheGroundAndInAir) {
  for (const auto& c : {loop("C1"), suspended(loop("C1"))}) {
    const auto r = exponent(c, 20, 140);
    SCOPED_TRACE(c.layout.ground ? "ground" : "air");
    EXPECT_EQ(r.renormalisations, 120);
    EXPECT_LT(std::abs(r.exponent), 3 * r.standard_error) << r.exponent << " ± " << r.standard_error;
    EXPECT_LT(r.standard_error, 0.02);
  }
}

TEST(ClosedLoopLyapunov, RestIsContracting) {
  auto c = loop("C1");
  c.robots.front().network.static_synapses = true;
  const auto r = exponent(c, 5, 45);
  EXPECT_LT(r.exponent + 3 * r.standard_error, 0.0) << r.exponent << " ± " << r.standard_error;
  // The slowest decay of a resting robot is of the order of 1/s.
  EXPECT_LT(r.exponent, -0.5);
}

TEST(ClosedLoopLyapunov, ChaosU4IsChaotic) {
  const auto r = exponent(loop("chaos-U4"), 30, 200);
  EXPECT_GT(r.exponent, 3 * r.standard_error) << r.exponent << " ± " << r.standard_error;
}

TEST(ClosedLoopLyapunov, BadOptionsAreNamed) {
  World w(loop("C1"));
  ClosedLoopLyapunovOptions o;
  o.interval = 0.0015;
  EXPECT_THROW(ClosedLoopLyapunov(w, o), InputError);
  o = {};
  o.d0 = 0;
  EXPECT_THROW(ClosedLoopLyapunov(w, o), InputError);
}

