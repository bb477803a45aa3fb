// The closed loop on ODE: physics with the controller off, the controlled
// robot's qualitative behaviour, conservation and constraint checks,
// reproducibility, environments and the summary statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "stsp/core/error.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/robot/state.hpp"
#include "stsp/robot/summary.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

StspParameters preset(const std::string& name) {
  return select_presets(load_presets(), name).front().apply();
}

WorldConfig controller_off() {
  WorldConfig c;
  c.robots.front().controller = Controller::Fixed;
  return c;
}

void advance(World& w, double t) {
  while (w.time() < t - 1e-12) w.step();
}

double norm2(const std::array<double, 3>& v) { return std::hypot(v[0], v[1]); }

}  // namespace

TEST(RobotPhysics, SurfaceMixingFollowsLpzRobots) {
  const auto c = mix_surfaces(Surface{}, Surface{}, 0.001);
  // kp = 100 * 40 * 40 / 80 = 2000, kd = 50 * (0.5 * 40 + 0.5 * 40) / 80 = 25.
  EXPECT_DOUBLE_EQ(c.mu, 0.64);
  EXPECT_DOUBLE_EQ(c.slip, 0.02);
  EXPECT_NEAR(c.erp, 2.0 / 27.0, 1e-15);
  EXPECT_NEAR(c.cfm, 1.0 / 27.0, 1e-15);
  // The same spring and damper at half the step.
  const auto h = mix_surfaces(Surface{}, Surface{}, 0.0005);
  EXPECT_NEAR(h.erp, 1.0 / 26.0, 1e-15);
  EXPECT_NEAR(h.cfm, 1.0 / 26.0, 1e-15);
}

TEST(RobotPhysics, RestingSphereStaysPut) {
  World w(controller_off());
  advance(w, 5.0);
  const auto s = w.robot(0);
  EXPECT_LT(std::hypot(s.position[0], s.position[1]), 1e-9);
  // Sunk into the soft contact by about its weight / kp = 4 * 9.81 / 2000 m.
  EXPECT_NEAR(s.position[2], 0.25 - 4 * 9.81 / 2000, 2e-3);
  // The vertical weight hangs m g / k below the centre; the others stay at 0.
  EXPECT_NEAR(s.xa[2], -9.81 / 120, 1e-4);
  EXPECT_NEAR(s.xa[0], 0.0, 1e-9);
  const auto d = w.diagnostics();
  EXPECT_LT(d.kinetic_energy, 1e-8);
  EXPECT_LT(d.slider_error, 1e-8);
}

TEST(RobotPhysics, PushedSphereRollsAndSlows) {
  auto c = controller_off();
  const double v0 = 1.0, r = c.body.radius;
  c.robots.front().velocity = {v0, 0, 0};
  c.robots.front().angular_velocity = {0, v0 / r, 0};  // rolling without slipping
  World w(c);
  double last_speed = v0, last_energy = INFINITY, speed_1s = 0;
  for (int k = 1; k <= 50; ++k) {
    advance(w, 0.1 * k);
    const auto s = w.robot(0);
    const double speed = norm2(s.velocity);
    const auto d = w.diagnostics();
    const double e = d.kinetic_energy + d.potential_energy;
    if (k > 2) {
      EXPECT_LE(speed, last_speed + 1e-3) << "t = " << w.time();
      EXPECT_LE(e, last_energy + 1e-3) << "t = " << w.time();
    }
    if (k == 10) speed_1s = speed;
    last_speed = speed;
    last_energy = e;
    EXPECT_LT(d.slider_error, 1e-5);
  }
  const auto s = w.robot(0);
  // It rolled forward along x and slowed down under the rolling friction.
  EXPECT_GT(s.position[0], 0.3);
  EXPECT_LT(std::abs(s.position[1]), 0.05);
  EXPECT_LT(last_speed, 0.05 * v0);
  // Rolling: ½ (m_tot + I/R²) v² loses c ω² = c v²/R², so the rolling
  // friction alone makes v decay at the rate c / (R² m_tot + I), with
  // m_tot = 4 kg and I = 0.028 kg m² (shell and weights). The rest of the
  // decay is the weights swinging on their damped springs as the rods turn
  // through the vertical, and the soft contact: measured without the torque.
  auto rate_after_1s = [&](double friction) {
    auto q = c;
    q.body.rolling_friction = friction;
    World wq(q);
    advance(wq, 1.0);
    return -std::log(norm2(wq.robot(0).velocity) / v0);
  };
  EXPECT_NEAR(-std::log(speed_1s / v0), rate_after_1s(0.3), 1e-12);
  const double predicted = 0.3 / (r * r * 4.0 + 0.028);
  const double other = rate_after_1s(0.0);
  EXPECT_GT(other, 0.0);
  EXPECT_NEAR(rate_after_1s(0.3) - other, predicted, 0.15 * predicted);
}

TEST(RobotPhysics, SliderSignAndMomentumInAir) {
  // Pushing weight 1 to +0.1 m along the body x axis moves the shell the
  // other way so that the centre of mass stays: x_shell = -0.1 m / 4.
  auto c = controller_off();
  c.layout = open_layout(false);
  c.gravity = 0.0;
  c.robots.front().fixed_targets = {0.1, 0.0, 0.0};
  World w(c);
  const auto com0 = w.diagnostics().centre_of_mass;
  advance(w, 3.0);
  const auto s = w.robot(0);
  EXPECT_NEAR(s.xa[0], 0.1, 1e-6);
  EXPECT_NEAR(s.position[0], -0.025, 1e-6);
  const auto d = w.diagnostics();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d.centre_of_mass[static_cast<std::size_t>(i)],
                com0[static_cast<std::size_t>(i)], 1e-9);
    EXPECT_NEAR(d.momentum[static_cast<std::size_t>(i)], 0.0, 1e-9);
  }
}

TEST(RobotLoop, StaticSynapsesComeToRest) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  c.robots.front().network.static_synapses = true;
  World w(c);
  advance(w, 25.0);
  const auto a = w.robot(0);
  advance(w, 30.0);
  const auto b = w.robot(0);
  EXPECT_LT(norm2(b.velocity), 1e-4);
  EXPECT_LT(std::hypot(b.position[0] - a.position[0], b.position[1] - a.position[1]), 1e-3);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(b.xa[i], a.xa[i], 1e-4);
}

TEST(RobotLoop, GravityOffDoesNotTravel) {
  WorldConfig c;
  c.layout = open_layout(false);
  c.gravity = 0.0;
  c.robots.front().network = preset("C1");
  World w(c);
  const auto com0 = w.diagnostics().centre_of_mass;
  double xa_min = 0, xa_max = 0, max_offset = 0;
  for (int k = 1; k <= 200; ++k) {
    advance(w, 0.1 * k);
    const auto s = w.robot(0);
    xa_min = std::min(xa_min, s.xa[0]);
    xa_max = std::max(xa_max, s.xa[0]);
    max_offset = std::max(max_offset, std::hypot(s.position[0], s.position[1]));
  }
  const auto d = w.diagnostics();
  // Only internal forces and the friction torque act: the centre of mass stays.
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(d.centre_of_mass[i], com0[i], 1e-8);
  // The weights oscillate over most of the target range, the shell only jiggles.
  EXPECT_GT(xa_max - xa_min, 0.15);
  EXPECT_LT(max_offset, 0.1);
  EXPECT_LT(d.slider_error, 1e-4);
}

TEST(RobotLoop, C1WithStspMoves) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  World w(c);
  const auto rec = run(w, 20.0, 0.01);
  EXPECT_GT(w.path_length(0), 3.0);
  EXPECT_LT(rec.max_slider_error, 1e-4);
  EXPECT_LT(rec.max_kinetic_energy, 10.0);
  const auto s = summarise(rec.tracks.front(), 5.0, 1.0, 3.0);
  EXPECT_GT(s.mean_speed, 0.1);
  EXPECT_TRUE(std::isfinite(s.weight_period.period));
}

TEST(RobotLoop, ServoActuatorMovesWithinItsStops) {
  WorldConfig c;
  c.actuator = Actuator::Servo;
  c.robots.front().network = preset("C1");
  World w(c);
  const auto rec = run(w, 10.0, 0.01);
  EXPECT_GT(w.path_length(0), 1.0);
  const double stop = 1.3 * 0.125;
  for (const auto& xa : rec.tracks.front().xa)
    for (double v : xa) EXPECT_LE(std::abs(v), stop + 1e-3);
}

TEST(RobotLoop, RepeatRunsAreBitIdentical) {
  auto make = [](std::uint64_t seed) {
    WorldConfig c;
    c.seed = seed;
    c.robots.front().network = preset("chaos-U1b");
    c.robots.front().noise_sigma = 0.05;
    return c;
  };
  auto final_state = [](const WorldConfig& c) {
    World w(c);
    advance(w, 3.0);
    return w.robot(0);
  };
  const auto a = final_state(make(7)), b = final_state(make(7)), other = final_state(make(8));
  EXPECT_EQ(0, std::memcmp(a.position.data(), b.position.data(), sizeof(a.position)));
  EXPECT_EQ(0, std::memcmp(a.quaternion.data(), b.quaternion.data(), sizeof(a.quaternion)));
  EXPECT_EQ(0, std::memcmp(a.network.data(), b.network.data(), 9 * sizeof(double)));
  EXPECT_NE(a.position[0], other.position[0]);  // the seed does reach the noise
}

// The replay baseline of bench_robot is only fair if it is the same physics:
// the slider forces of a closed-loop run, replayed without the network, give
// the same bodies to the last bit, in the maze (contacts with walls) and with
// the servo (its speed limit acts after the forces) too.
TEST(RobotLoop, ReplayedSliderForcesRepeatTheRunBitForBit) {
  auto check = [](WorldConfig c, const std::string& what) {
    constexpr int kSteps = 3000;
    World loop(c);
    auto forces = std::make_shared<std::vector<std::array<double, 3>>>();
    for (int k = 0; k < kSteps; ++k) {
      loop.step();
      forces->push_back(loop.slider_forces(0));
    }
    c.robots.front().controller = Controller::Replay;
    c.robots.front().replay_forces = forces;
    World replay(c);
    for (int k = 0; k < kSteps; ++k) replay.step();
    const auto a = loop.robot(0), b = replay.robot(0);
    EXPECT_EQ(0, std::memcmp(a.position.data(), b.position.data(), sizeof(a.position))) << what;
    EXPECT_EQ(0, std::memcmp(a.quaternion.data(), b.quaternion.data(), sizeof(a.quaternion)))
        << what;
    EXPECT_EQ(0, std::memcmp(a.xa.data(), b.xa.data(), sizeof(a.xa))) << what;
    EXPECT_GT(std::hypot(a.position[0], a.position[1]), 0.05) << what << ": the robot moved";
    EXPECT_EQ(replay.slider_forces(0), forces->back()) << what;
    // One step past the recording: refused, not made up.
    EXPECT_THROW(replay.step(), NumericalError) << what;
  };
  WorldConfig open;
  open.robots.front().network = preset("C1");
  open.robots.front().noise_sigma = 0.05;  // the replay draws no noise: the forces carry it
  check(open, "open ground, noisy sensors");
  WorldConfig maze;
  maze.layout = load_maze(default_maze_path());
  maze.robots.front().network = preset("chaos-U4");
  check(maze, "maze");
  WorldConfig servo;
  servo.actuator = Actuator::Servo;
  servo.robots.front().network = preset("C1");
  check(servo, "servo");
  WorldConfig none;
  none.robots.front().controller = Controller::Replay;
  EXPECT_THROW(World{none}, InputError);  // nothing to replay
}

TEST(RobotLoop, HalvingTheStepConverges) {
  auto end_position = [](double dt) {
    WorldConfig c;
    c.dt = dt;
    c.robots.front().network = preset("C1");
    World w(c);
    advance(w, 5.0);
    return w.robot(0).position;
  };
  const auto p1 = end_position(0.001), p2 = end_position(0.0005), p4 = end_position(0.00025);
  const double e1 = std::hypot(p1[0] - p2[0], p1[1] - p2[1]);
  const double e2 = std::hypot(p2[0] - p4[0], p2[1] - p4[1]);
  EXPECT_LT(e1, 0.05);
  EXPECT_LT(e2, 0.75 * e1);  // first order or better
}

TEST(RobotLoop, BlowUpIsReportedWithItsTime) {
  auto c = controller_off();
  c.layout = open_layout(false);  // no ground, but gravity: a free fall
  c.world_limit = 20.0;
  World w(c);
  try {
    advance(w, 10.0);
    FAIL() << "the fall was not detected";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("left the world"), std::string::npos) << m;
    // |z| = 20 m after t = sqrt(2 * 19.75 / 9.81) = 2.007 s
    EXPECT_NE(m.find("t = 2.0"), std::string::npos) << m;
  }
}

TEST(RobotWorld, RobotsCollideWithEachOther) {
  auto c = controller_off();
  RobotConfig a = c.robots.front(), b = a;
  a.start = std::array<double, 2>{0.0, 0.0};
  b.start = std::array<double, 2>{1.0, 0.0};
  a.velocity = {1.0, 0, 0};
  a.angular_velocity = {0, 4.0, 0};
  b.velocity = {-1.0, 0, 0};
  b.angular_velocity = {0, -4.0, 0};
  c.robots = {a, b};
  World w(c);
  double closest = INFINITY;
  for (int k = 0; k < 2000; ++k) {
    w.step();
    const auto pa = w.robot(0).position, pb = w.robot(1).position;
    closest = std::min(closest, std::hypot(pa[0] - pb[0], pa[1] - pb[1]));
  }
  EXPECT_GT(closest, 0.45);  // soft contact: a little overlap, no passing through
  EXPECT_LT(closest, 0.52);  // they did meet
  EXPECT_LT(w.robot(0).position[0], 0.3);
}

TEST(RobotWorld, PushedRobotMovesABlock) {
  auto c = controller_off();
  c.layout.blocks = {{0.8, 0.0}};
  c.robots.front().velocity = {1.5, 0, 0};
  c.robots.front().angular_velocity = {0, 6.0, 0};
  World w(c);
  const auto b0 = w.block_positions().front();
  advance(w, 2.0);
  const auto b1 = w.block_positions().front();
  EXPECT_GT(b1[0] - b0[0], 0.01);
}

TEST(RobotWorld, MazeWallsStopTheRobot) {
  auto c = controller_off();
  c.layout = parse_maze("#####\n#R..#\n#####\n", "test", 1.0);
  c.robots.front().velocity = {5.0, 0, 0};
  c.robots.front().angular_velocity = {0, 20.0, 0};
  World w(c);
  double xmax = 0;
  for (int k = 0; k < 4000; ++k) {
    w.step();
    xmax = std::max(xmax, w.robot(0).position[0]);
  }
  // The east wall's face is at x = 3.5 m and the sphere's radius 0.25 m; the
  // soft contact (kp = 2000 N/m) lets it dent in by several centimetres at
  // this speed, but the centre never reaches the wall and it comes back out.
  EXPECT_GT(xmax, 3.2);
  EXPECT_LT(xmax, 3.45);
  EXPECT_LT(w.robot(0).position[0], 3.26);
}

TEST(RobotEnvironment, MazeMapParses) {
  const auto l = parse_maze("; comment\n####\n#RB#\n# .#\n####\n", "m", 2.0);
  ASSERT_EQ(l.starts.size(), 1u);
  EXPECT_DOUBLE_EQ(l.starts[0][0], 2.0);
  EXPECT_DOUBLE_EQ(l.starts[0][1], 4.0);
  ASSERT_EQ(l.blocks.size(), 1u);
  EXPECT_DOUBLE_EQ(l.blocks[0][0], 4.0);
  // Rows of walls merge: top and bottom are one box each, the sides two cells.
  ASSERT_EQ(l.walls.size(), 6u);
  EXPECT_DOUBLE_EQ(l.walls[0].sx, 8.0);
  EXPECT_DOUBLE_EQ(l.walls[0].cx, 3.0);
  EXPECT_TRUE(l.ground);
}

TEST(RobotEnvironment, MazeErrorsNameLineAndColumn) {
  try {
    parse_maze("; c\n###\n#R#\n#x#\n", "bad.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt: line 4, column 2"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_maze("###\n#.#\n", "nostart"), InputError);
  EXPECT_THROW(load_maze("/nonexistent/maze.txt"), InputError);
  EXPECT_NO_THROW(load_maze(default_maze_path()));
}

TEST(RobotEnvironment, ArenaBlocksAreSeededAndClear) {
  const auto a = arena_layout(6, 4, 5, 3), b = arena_layout(6, 4, 5, 3);
  ASSERT_EQ(a.blocks.size(), 5u);
  EXPECT_EQ(a.walls.size(), 4u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(a.blocks[i], b.blocks[i]);
    EXPECT_GT(std::hypot(a.blocks[i][0], a.blocks[i][1]), 0.8);
    EXPECT_LT(std::abs(a.blocks[i][0]), 2.7);
  }
  EXPECT_THROW(arena_layout(1, 4, 0, 1), InputError);
  EXPECT_THROW(arena_layout(2, 2, 50, 1), InputError);
}

TEST(RobotConfigCheck, BadValuesAreNamed) {
  WorldConfig c;
  c.dt = 0;
  EXPECT_THROW(World{c}, InputError);
  c = WorldConfig{};
  c.robots.front().network.n = 4;
  EXPECT_THROW(World{c}, InputError);
  c = WorldConfig{};
  c.robots.front().noise_sigma = -1;
  EXPECT_THROW(World{c}, InputError);
  c = WorldConfig{};
  c.robots.push_back(c.robots.front());
  c.layout.starts.resize(1);
  EXPECT_THROW(World{c}, InputError);  // no start for robot 2
  EXPECT_THROW(parse_actuator("motor"), InputError);
}

// State save and restore: a run of 2T equals a run of T, saved, loaded into a
// fresh World and run for T more, to the last bit of every body, network,
// servo and noise generator.
namespace {

WorldConfig chaotic_noisy() {
  WorldConfig c;
  c.robots.front().network = preset("chaos-U1b");
  c.robots.front().noise_sigma = 0.05;
  c.seed = 11;
  return c;
}

// Three robots and blocks in an arena: collisions, the collision order and
// blocks that come to rest and are pushed again.
WorldConfig crowded_arena() {
  WorldConfig c;
  c.layout = arena_layout(3.0, 3.0, 6, 5, 3);
  RobotConfig r;
  r.network = preset("chaos-U1b");
  c.robots = {r, r, r};
  c.robots[1].network = preset("C1");
  c.robots[2].heading = 2.0;
  c.robots[2].velocity = {0.5, 0.2, 0.0};
  return c;
}

WorldConfig servo_loop() {
  WorldConfig c;
  c.actuator = Actuator::Servo;
  c.servo.ki = 2.0;
  c.robots.front().network = preset("S2");
  return c;
}

void expect_save_load_identity(const WorldConfig& c, double t) {
  World straight(c);
  advance(straight, 2 * t);
  World first(c);
  advance(first, t);
  const std::string saved = state_json(first);
  World second(c);
  restore_state_json(second, saved, "memory");
  EXPECT_EQ(state_json(second), saved);  // the restore itself is exact
  advance(second, 2 * t);
  EXPECT_EQ(second.steps(), straight.steps());
  EXPECT_EQ(state_json(second), state_json(straight));
}

}  // namespace

TEST(RobotState, SaveLoadContinuesBitForBitWithNoiseAndChaos) {
  expect_save_load_identity(chaotic_noisy(), 5.0);
}

TEST(RobotState, SaveLoadContinuesBitForBitWithRobotsAndBlocks) {
  const auto c = crowded_arena();
  expect_save_load_identity(c, 6.0);
  // The arena run did exercise what it is meant to: blocks at rest, out of
  // the solver, and blocks that were moved.
  World w(c);
  const auto b0 = w.block_positions();
  advance(w, 12.0);
  const auto s = w.snapshot();
  int resting = 0;
  for (const auto& b : s.blocks) resting += b.enabled ? 0 : 1;
  EXPECT_GT(resting, 0);
  double moved = 0;
  const auto b1 = w.block_positions();
  for (std::size_t i = 0; i < b0.size(); ++i)
    moved = std::max(moved, std::hypot(b1[i][0] - b0[i][0], b1[i][1] - b0[i][1]));
  EXPECT_GT(moved, 0.01);
}

TEST(RobotState, SaveLoadContinuesBitForBitWithTheServo) {
  expect_save_load_identity(servo_loop(), 4.0);
}

TEST(RobotState, ForeignOrBrokenStatesAreRefusedByName) {
  const auto c = chaotic_noisy();
  World w(c);
  advance(w, 0.5);
  const std::string good = state_json(w);
  auto refused = [&](const WorldConfig& cfg, const std::string& text) -> std::string {
    World target(cfg);
    try {
      restore_state_json(target, text, "s.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  auto contains = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  EXPECT_EQ(refused(c, good), "accepted");
  // Other network parameters: a continuation, accepted.
  auto other_point = c;
  other_point.robots.front().network.w0 = 250;
  EXPECT_EQ(refused(other_point, good), "accepted");
  auto two = c;
  two.robots.push_back(two.robots.front());
  EXPECT_TRUE(contains(refused(two, good), "another world: world.robots is 1 there, 2 here"));
  auto air = c;
  air.layout = open_layout(false);
  EXPECT_TRUE(contains(refused(air, good), "world.ground"));
  auto half = c;
  half.dt = 0.0005;
  EXPECT_TRUE(contains(refused(half, good), "world.dt_s"));
  EXPECT_TRUE(contains(refused(c, edited("\"version\": 1", "\"version\": 2")), "s.json: version"));
  EXPECT_TRUE(contains(refused(c, edited("\"path_m\"", "\"path\"")), "robots[0].path"));
  EXPECT_TRUE(contains(refused(c, edited("\"servo_started\": false", "\"servo_started\": 0")),
                       "robots[0].servo_started: is not true or false"));
  EXPECT_TRUE(contains(refused(c, edited("\"noise_state\": \"", "\"noise_state\": \"x")),
                       "noise generator state"));
  auto moved = w.snapshot();
  moved.robots[0].slider_position[1] += 0.01;
  World target(c);
  try {
    target.restore(moved);
    ADD_FAILURE() << "a slider off its body was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "slider 2 position and rate")) << e.what();
  }
  EXPECT_TRUE(contains(refused(c, good.substr(0, good.size() / 2)), "not JSON"));
  EXPECT_TRUE(contains(refused(c, "{\"format\": \"something else\"}"), "s.json: format"));
}

TEST(RobotEnvironment, ArenaAndOpenGroundOfferAStartPerRobot) {
  const auto a = arena_layout(6, 6, 4, 2, 5);
  ASSERT_EQ(a.starts.size(), 5u);
  for (std::size_t i = 0; i < a.starts.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE(std::hypot(a.starts[i][0] - a.starts[j][0], a.starts[i][1] - a.starts[j][1]),
                1.0 - 1e-12);
    for (const auto& b : a.blocks)
      EXPECT_GT(std::hypot(a.starts[i][0] - b[0], a.starts[i][1] - b[1]), 0.8);
  }
  EXPECT_EQ(arena_layout(6, 6, 0, 2, 1).starts.front(), (std::array<double, 2>{0.0, 0.0}));
  EXPECT_THROW(arena_layout(2, 2, 0, 1, 5), InputError);
  EXPECT_EQ(open_layout(true, 12).starts.size(), 12u);
  WorldConfig c;
  c.layout = arena_layout(6, 6, 0, 1, 4);
  c.robots.assign(4, c.robots.front());
  World w(c);
  EXPECT_EQ(w.robot_count(), 4);
}

// The ground is isotropic: a robot started a quarter turn about the vertical
// moves along the same path turned by a quarter turn.
TEST(RobotWorld, HeadingTurnsThePath) {
  WorldConfig c;
  c.robots.front().network = preset("C1");
  World straight(c);
  c.robots.front().heading = 0.5 * M_PI;
  World turned(c);
  advance(straight, 5.0);
  advance(turned, 5.0);
  const auto a = straight.robot(0), b = turned.robot(0);
  EXPECT_GT(std::hypot(a.position[0], a.position[1]), 0.3);
  EXPECT_NEAR(b.position[0], -a.position[1], 1e-6);
  EXPECT_NEAR(b.position[1], a.position[0], 1e-6);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(b.xa[i], a.xa[i], 1e-6);
}

// The controller reads the sliders from the bodies' states, not through
// ODE's joint getters: the two agree to the last bit at every step, on open
// ground, in the maze, with the servo, and with three robots among blocks,
// one of them turned (its rods off the world axes).
TEST(RobotLoop, SlidersAreReadAsOdeReadsThem) {
  auto check = [](const WorldConfig& c, const std::string& what) {
    World w(c);
    for (int k = 0; k < 4000; ++k) {
      w.step();
      ASSERT_EQ(w.diagnostics().slider_reading_error, 0.0) << what << ", step " << k;
    }
    EXPECT_GT(w.robot(0).xa_rate[0] * w.robot(0).xa_rate[0] +
                  w.robot(0).xa_rate[1] * w.robot(0).xa_rate[1],
              0.0)
        << what << ": the weights move";
  };
  WorldConfig open;
  open.robots.front().network = preset("C1");
  check(open, "open ground");
  WorldConfig maze;
  maze.layout = load_maze(default_maze_path());
  maze.robots.front().network = preset("chaos-U4");
  check(maze, "maze");
  check(servo_loop(), "servo");
  check(crowded_arena(), "three robots among blocks");
}
