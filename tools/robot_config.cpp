// The world of `stsp robot`: environment, actuator, solver and the starts
// of every robot, from the options.
#include <fmt/format.h>

#include "robot_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/parse.hpp"

namespace stsp::cli {

using namespace stsp::robot;

namespace {

// The entry of a per-robot option for robot i: the same for all robots when
// given once, robot i's when given once per robot.
template <typename T>
const T* for_robot(const std::vector<T>& given, std::size_t i, std::size_t robots,
                   const std::string& flag) {
  if (given.empty()) return nullptr;
  if (given.size() != 1 && given.size() != robots)
    throw InputError(fmt::format("{} is given {} times for {} robots: give it once, or once per "
                                 "robot",
                                 flag, given.size(), robots));
  return &given[given.size() == 1 ? 0 : i];
}

template <std::size_t N>
std::array<double, N> parse_vector(const std::string& text, const std::string& what,
                                   const std::string& names) {
  const auto v = parse_double_list(text, what);
  if (v.size() != N)
    throw InputError(fmt::format("{} '{}' has {} values, not {} ({})", what, text, v.size(), N,
                                 names));
  std::array<double, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

void apply_starts(const RobotOptions& o, std::vector<RobotConfig>& robots) {
  const std::size_t n = robots.size();
  const std::vector<std::string> headings =
      o.heading.empty() ? std::vector<std::string>{} : split(o.heading, ',');
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = robots[i];
    if (const auto* x = for_robot(o.x0, i, n, "--x0")) {
      const auto v = parse_double_list(*x, "--x0");
      if (v.size() != 9)
        throw InputError(fmt::format("--x0 '{}' has {} values, not 9 (x1,x2,x3,u1,u2,u3,phi1,"
                                     "phi2,phi3)",
                                     *x, v.size()));
      r.initial_network = Eigen::Map<const Vec>(v.data(), 9);
    }
    if (const auto* x = for_robot(o.position, i, n, "--position"))
      r.start = parse_vector<2>(*x, "--position", "x,y in m");
    if (const auto* x = for_robot(o.velocity, i, n, "--velocity"))
      r.velocity = parse_vector<3>(*x, "--velocity", "vx,vy,vz in m/s");
    if (const auto* x = for_robot(o.spin, i, n, "--spin"))
      r.angular_velocity = parse_vector<3>(*x, "--spin", "wx,wy,wz in rad/s");
    if (const auto* h = for_robot(headings, i, n, "--heading"))
      r.heading = parse_double(*h, "--heading");
  }
}

}  // namespace

WorldConfig world_config(const RobotOptions& o, const StspParameters& p, EnvironmentKind env) {
  if (o.robots < 1) throw InputError(fmt::format("--robots {} must be >= 1", o.robots));
  WorldConfig c;
  c.dt = o.dt;
  c.actuator = parse_actuator(o.actuator);
  c.controller_step = parse_controller_step(o.controller_step);
  if (o.servo_kd) {
    // The library reads a negative gain as "the default"; a user's is an error.
    if (!(*o.servo_kd >= 0))
      throw InputError(fmt::format("--servo-kd {} s must be >= 0", *o.servo_kd));
    c.servo.kd = *o.servo_kd;
  }
  c.servo.ki = o.servo_ki;
  c.seed = o.seed;
  c.quick_iterations = o.quick;
  c.world_limit = o.world_limit;
  switch (env) {
    case EnvironmentKind::Open: c.layout = open_layout(true, o.robots); break;
    case EnvironmentKind::Air:
      c.layout = open_layout(false, o.robots);
      c.gravity = 0.0;
      break;
    case EnvironmentKind::Arena:
      c.layout = arena_layout(o.arena_width, o.arena_height, o.blocks, o.seed, o.robots);
      break;
    case EnvironmentKind::Maze:
      c.layout = load_maze(o.map.empty() ? default_maze_path() : std::filesystem::path(o.map),
                           o.cell);
      break;
  }
  if (o.gravity) c.gravity = *o.gravity;
  RobotConfig r;
  r.network = p;
  r.noise_sigma = o.noise;
  c.robots.assign(static_cast<std::size_t>(o.robots), r);
  apply_starts(o, c.robots);
  c.validate();
  return c;
}

}  // namespace stsp::cli
