#include "stsp/robot/state.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "stsp/core/error.hpp"
#include "stsp/io/output_file.hpp"
#include "stsp/io/table.hpp"

namespace stsp::robot {

namespace {

using nlohmann::ordered_json;
constexpr const char* format_name = "stsp robot state";

template <std::size_t N>
ordered_json array(const std::array<double, N>& a) {
  ordered_json j = ordered_json::array();
  for (double v : a) j.push_back(v);
  return j;
}

ordered_json array(const Vec& v) {
  ordered_json j = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

ordered_json body_json(const BodySnapshot& b) {
  return {{"position", array(b.position)},
          {"quaternion", array(b.quaternion)},
          {"velocity", array(b.velocity)},
          {"angular_velocity", array(b.angular_velocity)}};
}

// What a state needs of the World it is loaded into. Network parameters,
// noise, gravity, friction and gains are left out on purpose: loading a state
// into a World that differs only there continues the motion under new
// parameters.
ordered_json world_identity(const WorldConfig& c) {
  ordered_json walls = ordered_json::array();
  for (const auto& w : c.layout.walls) walls.push_back({w.cx, w.cy, w.sx, w.sy});
  const auto& b = c.body;
  ordered_json controllers = ordered_json::array();
  for (const auto& r : c.robots)
    controllers.push_back(r.controller == Controller::Network ? "network"
                          : r.controller == Controller::Fixed ? "fixed"
                                                              : "replay");
  return {{"robots", c.robots.size()},
          {"dt_s", c.dt},
          {"actuator", actuator_name(c.actuator)},
          {"servo_joint_limit", c.servo.joint_limit},
          {"controllers", controllers},
          {"ground", c.layout.ground},
          {"wall_height_m", c.layout.wall_height},
          {"walls", walls},
          {"blocks", c.layout.blocks.size()},
          {"block_size_m", c.layout.block_size},
          {"block_mass_kg", c.layout.block_mass},
          {"shell_mass_kg", b.shell_mass},
          {"radius_m", b.radius},
          {"weight_mass_kg", b.weight_mass},
          {"weight_radius_m", b.weight_radius},
          {"noise_generator", World::noise_generator()}};
}

ordered_json world_parameters(const World& world) {
  const auto& c = world.config();
  ordered_json robots = ordered_json::array();
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    const auto& r = c.robots[i];
    const auto& p = r.network;
    robots.push_back({{"w0", p.w0},
                      {"z0", p.z0},
                      {"umax", p.umax},
                      {"gamma", p.gamma},
                      {"a", p.a},
                      {"tu", p.tu},
                      {"tphi", p.tphi},
                      {"p", p.p},
                      {"r", p.r},
                      {"static_synapses", p.static_synapses},
                      {"noise_sigma", r.noise_sigma}});
  }
  return {{"gravity", c.gravity},
          {"seed", c.seed},
          {"controller_step", controller_step_name(c.controller_step)},
          {"motor_power", c.body.motor_power},
          {"rolling_friction", c.body.rolling_friction},
          {"servo_kd", c.servo.kd},
          {"servo_ki", c.servo.ki},
          {"roughness", c.surface.roughness},
          {"robots", robots}};
}

// A strict reader: every field named by its path, every problem one line.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", source_, path, what));
  }

  // The object at `path` must have exactly the keys `keys`.
  void keys(const ordered_json& j, const std::string& path,
            std::initializer_list<const char*> keys) const {
    if (!j.is_object()) fail(path, "is not an object");
    std::set<std::string> want(keys.begin(), keys.end());
    for (const auto& k : want)
      if (!j.contains(k)) fail(join(path, k), "is missing");
    for (const auto& [k, v] : j.items())
      if (!want.count(k)) fail(join(path, k), "is not a field of a robot state");
  }

  double number(const ordered_json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "is not a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "is not finite");
    return v;
  }

  long integer(const ordered_json& j, const std::string& path) const {
    if (!j.is_number_integer()) fail(path, "is not an integer");
    return j.get<long>();
  }

  bool boolean(const ordered_json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "is not true or false");
    return j.get<bool>();
  }

  std::string text(const ordered_json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "is not a string");
    return j.get<std::string>();
  }

  template <std::size_t N>
  std::array<double, N> numbers(const ordered_json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != N) fail(path, fmt::format("is not a list of {} numbers", N));
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = number(j[i], fmt::format("{}[{}]", path, i));
    return a;
  }

  const ordered_json& list(const ordered_json& j, const std::string& path,
                           std::size_t size) const {
    if (!j.is_array() || j.size() != size) fail(path, fmt::format("is not a list of {}", size));
    return j;
  }

  BodySnapshot body(const ordered_json& j, const std::string& path) const {
    keys(j, path, {"position", "quaternion", "velocity", "angular_velocity"});
    BodySnapshot b;
    b.position = numbers<3>(j["position"], path + ".position");
    b.quaternion = numbers<4>(j["quaternion"], path + ".quaternion");
    b.velocity = numbers<3>(j["velocity"], path + ".velocity");
    b.angular_velocity = numbers<3>(j["angular_velocity"], path + ".angular_velocity");
    return b;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

}  // namespace

std::string state_json(const World& world) {
  const WorldSnapshot s = world.snapshot();
  ordered_json robots = ordered_json::array();
  for (const auto& r : s.robots) {
    ordered_json weights = ordered_json::array();
    for (const auto& w : r.weights) weights.push_back(body_json(w));
    robots.push_back({{"network", array(r.network)},
                      {"shell", body_json(r.shell)},
                      {"weights", weights},
                      {"slider_position_m", array(r.slider_position)},
                      {"slider_rate_m_s", array(r.slider_rate)},
                      {"servo_integral", array(r.servo_integral)},
                      {"servo_last_error_m", array(r.servo_last_error)},
                      {"servo_started", r.servo_started},
                      {"path_m", r.path},
                      {"last_xy_m", array(r.last_xy)},
                      {"noise_state", r.noise_state}});
  }
  ordered_json blocks = ordered_json::array();
  for (const auto& b : s.blocks)
    blocks.push_back(
        {{"body", body_json(b.body)}, {"enabled", b.enabled}, {"idle_steps", b.idle_steps}});
  const ordered_json doc = {{"format", format_name},
                            {"version", state_format_version},
                            {"world", world_identity(world.config())},
                            {"parameters", world_parameters(world)},
                            {"time_s", world.time()},
                            {"steps", s.steps},
                            {"solver_messages", s.solver_messages},
                            {"collision_order", s.collision_order},
                            {"robots", robots},
                            {"blocks", blocks}};
  return doc.dump(1) + "\n";
}

void restore_state_json(World& world, const std::string& text, const std::string& source) {
  ordered_json doc;
  try {
    doc = ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message carries its own "[json.exception...]" prefix; the
    // byte position is what a reader needs.
    throw InputError(fmt::format("{}: not JSON (syntax error at byte {})", source, e.byte));
  } catch (const nlohmann::json::exception& e) {
    // Valid syntax the parser cannot hold, e.g. a number beyond a double.
    throw InputError(fmt::format("{}: not a state file this toolkit reads ({})", source,
                                 e.what()));
  }
  const Reader in(source);
  if (!doc.is_object()) in.fail("document", "is not a JSON object");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"] != format_name)
    in.fail("format", fmt::format("is not \"{}\"", format_name));
  if (!doc.contains("version")) in.fail("version", "is missing");
  const long version = in.integer(doc["version"], "version");
  if (version != state_format_version)
    in.fail("version", fmt::format("is {}; this build reads version {}", version,
                                   state_format_version));
  in.keys(doc, "", {"format", "version", "world", "parameters", "time_s", "steps",
                    "solver_messages", "collision_order", "robots", "blocks"});

  // The world it belongs to, field by field.
  const ordered_json here = world_identity(world.config());
  const ordered_json& there = doc["world"];
  if (!there.is_object()) in.fail("world", "is not an object");
  for (const auto& [key, value] : here.items()) {
    if (!there.contains(key)) in.fail("world." + key, "is missing");
    if (there[key] != value)
      throw InputError(fmt::format("{}: belongs to another world: world.{} is {} there, {} here",
                                   source, key, there[key].dump(), value.dump()));
  }
  for (const auto& [key, value] : there.items())
    if (!here.contains(key)) in.fail("world." + key, "is not a field of a robot state");
  if (!doc["parameters"].is_object()) in.fail("parameters", "is not an object");

  WorldSnapshot s;
  s.steps = in.integer(doc["steps"], "steps");
  if (s.steps < 0) in.fail("steps", "is negative");
  const double t = in.number(doc["time_s"], "time_s");
  if (t != static_cast<double>(s.steps) * world.config().dt)
    in.fail("time_s", fmt::format("{} s is not steps x dt = {} s", t,
                                  static_cast<double>(s.steps) * world.config().dt));
  s.solver_messages = in.integer(doc["solver_messages"], "solver_messages");
  const std::size_t n_robots = world.config().robots.size();
  const std::size_t n_blocks = world.config().layout.blocks.size();
  const auto& order = in.list(doc["collision_order"], "collision_order", n_robots + n_blocks);
  for (std::size_t i = 0; i < order.size(); ++i)
    s.collision_order.push_back(
        static_cast<int>(in.integer(order[i], fmt::format("collision_order[{}]", i))));

  const auto& robots = in.list(doc["robots"], "robots", n_robots);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string path = fmt::format("robots[{}]", i);
    const auto& j = robots[i];
    in.keys(j, path,
            {"network", "shell", "weights", "slider_position_m", "slider_rate_m_s",
             "servo_integral", "servo_last_error_m", "servo_started", "path_m", "last_xy_m",
             "noise_state"});
    RobotSnapshot r;
    const auto net = in.numbers<9>(j["network"], path + ".network");
    r.network = Eigen::Map<const Vec>(net.data(), 9);
    r.shell = in.body(j["shell"], path + ".shell");
    const auto& weights = in.list(j["weights"], path + ".weights", 3);
    for (std::size_t w = 0; w < 3; ++w)
      r.weights[w] = in.body(weights[w], fmt::format("{}.weights[{}]", path, w));
    r.slider_position = in.numbers<3>(j["slider_position_m"], path + ".slider_position_m");
    r.slider_rate = in.numbers<3>(j["slider_rate_m_s"], path + ".slider_rate_m_s");
    r.servo_integral = in.numbers<3>(j["servo_integral"], path + ".servo_integral");
    r.servo_last_error = in.numbers<3>(j["servo_last_error_m"], path + ".servo_last_error_m");
    r.servo_started = in.boolean(j["servo_started"], path + ".servo_started");
    r.path = in.number(j["path_m"], path + ".path_m");
    r.last_xy = in.numbers<2>(j["last_xy_m"], path + ".last_xy_m");
    r.noise_state = in.text(j["noise_state"], path + ".noise_state");
    s.robots.push_back(std::move(r));
  }
  const auto& blocks = in.list(doc["blocks"], "blocks", n_blocks);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string path = fmt::format("blocks[{}]", i);
    in.keys(blocks[i], path, {"body", "enabled", "idle_steps"});
    BlockSnapshot b;
    b.body = in.body(blocks[i]["body"], path + ".body");
    b.enabled = in.boolean(blocks[i]["enabled"], path + ".enabled");
    b.idle_steps = static_cast<int>(in.integer(blocks[i]["idle_steps"], path + ".idle_steps"));
    s.blocks.push_back(b);
  }
  try {
    world.restore(s);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
}

void save_state(const World& world, const std::filesystem::path& path) {
  OutputFile out(path.string());
  out.stream() << state_json(world);
  out.commit();
}

void load_state(World& world, const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read state file '{}'", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  restore_state_json(world, ss.str(), path.string());
}

}  // namespace stsp::robot
