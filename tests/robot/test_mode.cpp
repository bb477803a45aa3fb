// The mode classifier: on trajectories made to be a circle, loops whose
// centre precesses, a straight meander, a random walk, an internal torus and
// rest, and on the robot itself.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "stsp/model/presets.hpp"
#include "stsp/robot/mode.hpp"

using namespace stsp;
using namespace stsp::robot;

namespace {

using C = std::complex<double>;
constexpr double T = 4.5;  // period of the made-up network [s]
constexpr double h = 0.01;

// A track from a planar path z(t) and a network/weight signal per time.
Track make_track(double t_end, const std::function<C(double)>& path,
                 const std::function<std::array<double, 9>(double)>& network) {
  Track tr;
  tr.interval = h;
  double length = 0;
  C last = path(0.0);
  for (long k = 0; static_cast<double>(k) * h <= t_end + 1e-9; ++k) {
    const double t = static_cast<double>(k) * h;
    const C z = path(t);
    length += std::abs(z - last);
    last = z;
    tr.t.push_back(t);
    tr.path.push_back(length);
    tr.xy.push_back({z.real(), z.imag()});
    const auto s = network(t);
    tr.network.push_back(s);
    // Weights follow the neurons' targets, as the robot's do.
    std::array<double, 3> xa{};
    for (int i = 0; i < 3; ++i) xa[i] = 0.125 * std::tanh(0.2 * s[i]);
    tr.xa.push_back(xa);
    tr.xt.push_back(xa);
  }
  return tr;
}

// A rotating wave: the three neurons one period apart by thirds.
std::array<double, 9> rotating_wave(double t) {
  std::array<double, 9> s{};
  const double w = 2 * M_PI / T;
  for (int i = 0; i < 3; ++i) {
    const double ph = w * t - 2 * M_PI * i / 3;
    s[i] = 10 * std::sin(ph) + 3 * std::sin(2 * ph);
    s[3 + i] = 1.0;
    s[6 + i] = 0.5 + 0.3 * std::cos(ph);
  }
  return s;
}

// Two weights alternate, the third does something else at the same period.
std::array<double, 9> two_plus_one(double t) {
  std::array<double, 9> s{};
  const double ph = 2 * M_PI * t / T;
  s[0] = 10 * std::sin(ph) + 3 * std::sin(2 * ph);
  s[1] = 10 * std::sin(ph + M_PI) + 3 * std::sin(2 * ph + 2 * M_PI);
  s[2] = 4 + 2 * std::cos(2 * ph);
  for (int i = 0; i < 3; ++i) {
    s[3 + i] = 1.0;
    s[6 + i] = 0.5 + 0.2 * std::cos(ph + i);
  }
  return s;
}

ModeResult classify(const Track& tr, double transient = 20.0) {
  return classify_mode(tr, transient, ModeContext{});
}

}  // namespace

TEST(ModeClassifier, ARigidlyTurningPathWithSmallWigglesIsACircle) {
  const double turn = -2.0;  // per period
  const auto tr = make_track(
      300, [&](double t) { return std::polar(1.0, turn * t / T) * (1.0 + 0.05 * std::polar(1.0, 2 * M_PI * t / T)); },
      rotating_wave);
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "circle") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "Z3") << m.reason;
  EXPECT_NEAR(m.period, T, 1e-6);
  EXPECT_NEAR(m.turn_per_period, turn, 1e-6);
  EXPECT_NEAR(m.radius, 1.0, 0.01);
  EXPECT_LT(m.returns.spread, 1e-6);
  for (const auto& w : m.weights) EXPECT_NEAR(w.period, T, 1e-3);
}

TEST(ModeClassifier, LoopsWhoseCentrePrecessesAreATorus) {
  // Petals: a small circle about a centre plus a larger loop per period,
  // the whole pattern turned by 0.7 rad per period.
  const auto tr = make_track(
      300,
      [&](double t) {
        return std::polar(1.0, 0.7 * t / T) * (0.3 + 0.5 * std::polar(1.0, 2 * M_PI * t / T));
      },
      rotating_wave);
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "torus") << m.reason;
  EXPECT_NEAR(m.turn_per_period, 0.7, 1e-6);
  EXPECT_LT(m.inner, 0.5);
}

TEST(ModeClassifier, AStraightMeanderIsASnake) {
  const auto tr = make_track(
      300, [&](double t) { return C(0.06 * t, 0.1 * std::sin(2 * M_PI * t / T)); }, two_plus_one);
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "snake") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "2+1") << m.reason;
  EXPECT_NEAR(m.displacement_per_period, 0.06 * T, 1e-6);
  EXPECT_NEAR(m.turn_per_period, 0.0, 1e-9);
  EXPECT_NEAR(m.shift[0], 0.5, 0.01);  // the two alternate
}

// A chaotic network (the Lorenz system, scaled) driving a random walk.
TEST(ModeClassifier, ARandomWalkOnAChaoticNetworkIsChaos) {
  std::vector<std::array<double, 3>> lorenz;
  std::array<double, 3> x{1, 1, 20};
  auto f = [](const std::array<double, 3>& v) {
    return std::array<double, 3>{10 * (v[1] - v[0]), v[0] * (28 - v[2]) - v[1],
                                 v[0] * v[1] - 8.0 / 3 * v[2]};
  };
  // Slowed down 8 times so a "period" is a few seconds, RK4 with small steps.
  const double dt = h / 8 / 10;
  for (long k = 0; static_cast<double>(k) <= 300 / h; ++k) {
    lorenz.push_back(x);
    for (int s = 0; s < 10; ++s) {
      auto add = [&](const std::array<double, 3>& a, const std::array<double, 3>& b, double c) {
        return std::array<double, 3>{a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]};
      };
      const auto k1 = f(x), k2 = f(add(x, k1, dt / 2)), k3 = f(add(x, k2, dt / 2)),
                 k4 = f(add(x, k3, dt));
      for (int i = 0; i < 3; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  std::mt19937_64 rng(3);
  std::normal_distribution<double> step(0.0, 0.02);
  std::vector<C> walk{0.0};
  for (std::size_t k = 1; k < lorenz.size(); ++k) walk.push_back(walk.back() + C(step(rng), step(rng)));
  const auto tr = make_track(
      300, [&](double t) { return walk[static_cast<std::size_t>(std::lround(t / h))]; },
      [&](double t) {
        const auto& v = lorenz[static_cast<std::size_t>(std::lround(t / h))];
        return std::array<double, 9>{v[2] - 24, v[0], v[1], 1, 1, 1, 0.5, 0.5, 0.5};
      });
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "chaos") << m.reason;
  EXPECT_GT(m.returns.stretch, 0.405) << m.reason;
  // With a measured exponent the verdict follows it.
  ModeContext ctx;
  ctx.lyapunov = 0.0;
  ctx.lyapunov_se = 0.01;
  EXPECT_EQ(mode_name(classify_mode(tr, 20, ctx).mode), "torus");
}

TEST(ModeClassifier, TwoIncommensurateFrequenciesInsideAreATorus) {
  const double w1 = 2 * M_PI / T, w2 = w1 * (std::sqrt(5.0) - 1) / 2 * 0.37;
  const auto tr = make_track(
      300, [&](double t) { return std::polar(0.8, 0.3 * t); },
      [&](double t) {
        std::array<double, 9> s{};
        for (int i = 0; i < 3; ++i) {
          s[i] = 10 * std::sin(w1 * t - 2 * M_PI * i / 3) + 3 * std::sin(w2 * t + i);
          s[3 + i] = 1.0;
          s[6 + i] = 0.5 + 0.2 * std::cos(w1 * t + i) + 0.1 * std::cos(w2 * t);
        }
        return s;
      });
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "torus") << m.reason;
  EXPECT_EQ(m.returns.period_returns, 0);
  EXPECT_LT(std::abs(m.returns.stretch), 0.2) << m.reason;
}

TEST(ModeClassifier, StillnessIsRest) {
  const auto tr = make_track(
      100, [](double) { return C(0.3, -0.2); },
      [](double) { return std::array<double, 9>{-1, -1, -1, 1, 1, 1, 0.4, 0.4, 0.4}; });
  const auto m = classify(tr);
  EXPECT_EQ(mode_name(m.mode), "rest") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "Z3");
}

TEST(ModeClassifier, TheRuleNamesItsThresholds) {
  const std::string r = mode_rule();
  for (const char* part : {"rest", "snake", "circle", "torus", "chaos", "Z3", "2+1", "0.001"})
    EXPECT_NE(r.find(part), std::string::npos) << part;
}

// The robot from its default start on open ground.
namespace {

ModeResult robot_mode(const std::string& name, bool static_synapses, double t_end,
                      double transient) {
  WorldConfig c;
  c.robots.front().network = select_presets(load_presets(), name).front().apply();
  c.robots.front().network.static_synapses = static_synapses;
  World w(c);
  const auto rec = run(w, t_end, 0.01);
  return classify_mode(rec.tracks.front(), transient, ModeContext{});
}

}  // namespace

TEST(RobotMode, C1Circles) {
  const auto m = robot_mode("C1", false, 160, 60);
  EXPECT_EQ(mode_name(m.mode), "circle") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "Z3") << m.reason;
  EXPECT_NEAR(m.period, 4.7712, 1e-3);
}

TEST(RobotMode, S2IsASnakeWithTwoPlusOneWeights) {
  const auto m = robot_mode("S2", false, 160, 60);
  EXPECT_EQ(mode_name(m.mode), "snake") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "2+1") << m.reason;
}

TEST(RobotMode, T2IsATorus) {
  const auto m = robot_mode("T2", false, 200, 60);
  EXPECT_EQ(mode_name(m.mode), "torus") << m.reason;
  EXPECT_EQ(symmetry_name(m.symmetry), "Z3") << m.reason;
}

TEST(RobotMode, StaticSynapsesRest) {
  const auto m = robot_mode("C1", true, 60, 30);
  EXPECT_EQ(mode_name(m.mode), "rest") << m.reason;
}
