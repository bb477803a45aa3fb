#include "stsp/robot/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <fmt/format.h>
#include <sstream>

#include "ode.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"

namespace stsp::robot {

namespace ode {

namespace {
// ODE reports recoverable solver trouble (e.g. "LCP internal error") through
// a message handler that takes no user pointer. The count lives per thread,
// and each World reads the difference across its own step, so worlds never
// see each other's messages; the text goes nowhere, the count is reported.
thread_local long message_count = 0;
void count_message(int, const char*, va_list) { ++message_count; }
}  // namespace

long messages() { return message_count; }

void ensure_initialised() {
  struct Library {
    Library() {
      dInitODE2(0);
      dSetMessageHandler(&count_message);
    }
    ~Library() { dCloseODE(); }
  };
  static const Library library;
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace ode

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

bool positive(double v) { return std::isfinite(v) && v > 0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace

Actuator parse_actuator(const std::string& name) {
  if (name == "spring") return Actuator::Spring;
  if (name == "servo") return Actuator::Servo;
  throw InputError(fmt::format("actuator '{}' is unknown (known: spring, servo)", name));
}

std::string actuator_name(Actuator a) { return a == Actuator::Spring ? "spring" : "servo"; }

ControllerStep parse_controller_step(const std::string& name) {
  if (name == "rk4") return ControllerStep::Rk4;
  if (name == "euler") return ControllerStep::Euler;
  throw InputError(fmt::format("controller step '{}' is unknown (known: rk4, euler)", name));
}

std::string controller_step_name(ControllerStep s) {
  return s == ControllerStep::Rk4 ? "rk4" : "euler";
}

void BodyParameters::validate() const {
  require(positive(shell_mass), fmt::format("shell mass {} must be > 0 kg", shell_mass));
  require(positive(radius), fmt::format("radius {} must be > 0 m", radius));
  require(positive(weight_mass), fmt::format("weight mass {} must be > 0 kg", weight_mass));
  require(positive(weight_radius) && weight_radius < radius,
          fmt::format("weight radius {} must lie in (0, radius)", weight_radius));
  require(positive(motor_power), fmt::format("motor power {} must be > 0", motor_power));
  require(non_negative(rolling_friction),
          fmt::format("rolling friction {} must be >= 0", rolling_friction));
  require(non_negative(yaw_damping), fmt::format("yaw damping {} must be >= 0", yaw_damping));
  require(non_negative(yaw_threshold),
          fmt::format("yaw threshold {} must be >= 0", yaw_threshold));
}

void Surface::validate() const {
  require(non_negative(roughness), fmt::format("roughness {} must be >= 0", roughness));
  require(non_negative(slip), fmt::format("slip {} must be >= 0", slip));
  require(positive(hardness), fmt::format("hardness {} must be > 0", hardness));
  require(std::isfinite(elasticity) && elasticity >= 0 && elasticity <= 1,
          fmt::format("elasticity {} must lie in [0, 1]", elasticity));
}

ContactParameters mix_surfaces(const Surface& a, const Surface& b, double dt) {
  // LPZRobots' rule: a spring kp and damper kd from hardness and elasticity,
  // mapped onto ODE's soft ERP/CFM for step dt, so the contact stiffness
  // does not change with the step.
  const double h1 = a.hardness, h2 = b.hardness;
  const double kp = 100.0 * h1 * h2 / (h1 + h2);
  const double kd = 50.0 * ((1.0 - a.elasticity) * h2 + (1.0 - b.elasticity) * h1) / (h1 + h2);
  return {a.roughness * b.roughness, a.slip + b.slip, dt * kp / (dt * kp + kd),
          1.0 / (dt * kp + kd)};
}

void ServoParameters::validate() const {
  require(std::isfinite(kd), fmt::format("servo D gain {} is not finite", kd));
  require(kd < 0 || kd <= 10, fmt::format("servo D gain {} s must be <= 10 s", kd));
  require(non_negative(ki), fmt::format("servo I gain {} must be >= 0", ki));
  require(positive(joint_limit), fmt::format("servo joint limit {} must be > 0", joint_limit));
  require(positive(max_speed), fmt::format("servo speed cap {} must be > 0 m/s", max_speed));
}

void WorldConfig::validate() const {
  require(positive(dt) && dt <= 0.01, fmt::format("step dt = {} must lie in (0, 0.01] s", dt));
  require(std::isfinite(gravity), fmt::format("gravity {} is not finite", gravity));
  require(positive(world_limit), fmt::format("world limit {} must be > 0 m", world_limit));
  require(quick_iterations >= 0,
          fmt::format("quick-step iterations {} must be >= 0", quick_iterations));
  require(non_negative(block_idle_speed2) && non_negative(block_idle_spin2) &&
              block_idle_steps >= 1,
          "block rest thresholds must be >= 0 and the rest steps >= 1");
  body.validate();
  surface.validate();
  servo.validate();
  require(!robots.empty(), "the world needs at least one robot");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& r = robots[i];
    r.network.validate();
    require(r.network.n == 3,
            fmt::format("robot {} has {} neurons; the sphere has three rods, one neuron each",
                        i + 1, r.network.n));
    require(r.initial_network.size() == 0 || r.initial_network.size() == 9,
            fmt::format("robot {} initial network state has {} values, not 9", i + 1,
                        r.initial_network.size()));
    require(r.controller != Controller::Replay || (r.replay_forces && !r.replay_forces->empty()),
            fmt::format("robot {} replays slider forces but has none", i + 1));
    require(r.initial_network.allFinite(),
            fmt::format("robot {} initial network state is not finite", i + 1));
    // u and phi live in [1, U_max] and [0, 1]; a start outside leaves the
    // model's invariant set.
    for (int j = 0; r.initial_network.size() == 9 && j < 3; ++j) {
      const double u = r.initial_network[3 + j], phi = r.initial_network[6 + j];
      require(u >= 1.0 && u <= r.network.umax,
              fmt::format("robot {} initial u{} = {} lies outside [1, U_max = {}]", i + 1, j + 1,
                          u, r.network.umax));
      require(phi >= 0.0 && phi <= 1.0,
              fmt::format("robot {} initial phi{} = {} lies outside [0, 1]", i + 1, j + 1, phi));
    }
    require(non_negative(r.noise_sigma),
            fmt::format("robot {} sensor noise sigma {} must be >= 0", i + 1, r.noise_sigma));
    for (double v : r.fixed_targets)
      require(std::isfinite(v) && std::abs(v) <= body.radius,
              fmt::format("robot {} fixed target {} must lie in [-R, R]", i + 1, v));
    require(std::isfinite(r.heading),
            fmt::format("robot {} initial heading is not finite", i + 1));
    for (double v : r.velocity)
      require(std::isfinite(v), fmt::format("robot {} initial velocity is not finite", i + 1));
    for (double v : r.angular_velocity)
      require(std::isfinite(v),
              fmt::format("robot {} initial angular velocity is not finite", i + 1));
  }
}

namespace {

using V3 = std::array<double, 3>;

V3 vec3(const dReal* p) { return {p[0], p[1], p[2]}; }

// Body axis i (the rod of weight i) in world coordinates.
V3 body_axis(dBodyID b, int i) {
  const dReal* r = dBodyGetRotation(b);  // 3x4 row-major
  return {r[i], r[4 + i], r[8 + i]};
}

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

using Quaternion = std::array<double, 4>;

// Slider i of a robot: the weight's position along its rod and its rate,
// from the two bodies' states. The joints are made with every weight at the
// shell's centre and unrotated, so a slider's zero is the centre and its
// axis the weight's body axis i; the position is then that axis dotted with
// the weight's offset from the centre, and the rate the axis dotted with the
// weight's velocity less the axis dotted with the shell's. These are ODE's
// dJointGetSliderPosition and dJointGetSliderPositionRate for these joints,
// bit for bit (Diagnostics::slider_reading_error, tested at every step), for
// about 80 instructions a slider where the two calls take 130; the closed
// loop reads every slider at every step.
struct SliderReading {
  double position, rate;
};
// ps, vs: the shell's position and velocity (dBodyGetPosition, ...LinearVel).
SliderReading read_slider(dBodyID weight, const dReal* ps, const dReal* vs, int i) {
  const V3 axis = body_axis(weight, i);
  const dReal* pw = dBodyGetPosition(weight);
  const V3 offset{pw[0] - ps[0], pw[1] - ps[1], pw[2] - ps[2]};
  return {dot(axis, offset), dot(axis, vec3(dBodyGetLinearVel(weight))) - dot(axis, vec3(vs))};
}

// ODE normalises a quaternion whenever one is set, and normalising is not
// idempotent in floating point, so an orientation read back and set again
// may move by an ulp. Renormalising once after each step, and remembering
// what was handed to ODE, makes the orientation an exact function of a value
// that can be stored: setting it again gives the same bits.
void renormalise(dBodyID b, Quaternion& handed) {
  const dReal* q = dBodyGetQuaternion(b);
  handed = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, handed.data());
}

struct RobotBody {
  ode::Body shell;
  std::array<ode::Body, 3> weights;
  ode::Geom shell_geom;
  std::array<ode::Joint, 3> sliders;
  std::array<Quaternion, 4> handed{};  // shell, weights: see renormalise()

  OpenNetwork net;
  Controller controller;
  std::array<double, 3> fixed_targets;
  Vec s, k1, rates, xa_in;  // rates: the firing rates of s, from the k1 stage
  std::shared_ptr<const std::vector<std::array<double, 3>>> replay;
  std::array<double, 3> forces{};  // of the last step
  std::array<double, 3> integral{};  // servo I term
  std::array<double, 3> last_error{};
  bool servo_started = false;
  double noise_sigma;
  Random rng;  // sensor noise
  double path = 0.0;
  std::array<double, 2> last_xy{};

  RobotBody(const RobotConfig& c, std::uint64_t seed, std::uint64_t index)
      : net(c.network),
        controller(c.controller),
        fixed_targets(c.fixed_targets),
        s(c.initial_network.size() ? c.initial_network : net.default_initial_state()),
        k1(9), rates(3), xa_in(3),
        replay(c.replay_forces),
        noise_sigma(c.noise_sigma),
        rng(seed, {index}) {}

  double target(int i) const {
    if (controller == Controller::Fixed) return fixed_targets[i];
    const auto& p = net.params();
    return p.p * p.r * (2.0 * firing_rate(p.a, s[i]) - 1.0);
  }
};

struct BlockBody {
  ode::Body body;
  ode::Geom geom;
  Quaternion handed{1.0, 0.0, 0.0, 0.0};
  int idle_steps = 0;
};

}  // namespace

struct World::Impl {
  WorldConfig cfg;
  ContactParameters contact;
  double k_spring, gamma_spring, servo_kd, stop;
  // Declaration order is destruction order reversed: robots, blocks and
  // static geoms go before the contact group, the spaces, the world and the
  // world's own threading object (so that worlds can step in parallel).
  ode::Threading threading;
  ode::World world;
  // Moving geoms (shells, blocks) and static ones (ground, walls) live in two
  // spaces, so a step tests moving against moving and moving against static
  // but never the many static pairs (walls touching walls and the plane).
  ode::Space space, static_space;
  ode::JointGroup contacts;
  std::vector<ode::Geom> static_geoms;
  std::vector<BlockBody> blocks;
  std::vector<RobotBody> robots;
  long k = 0;
  long solver_messages = 0;

  explicit Impl(WorldConfig c) : cfg(std::move(c)) {
    cfg.validate();
    ode::ensure_initialised();
    const auto& b = cfg.body;
    contact = mix_surfaces(cfg.surface, cfg.surface, cfg.dt);
    k_spring = b.weight_mass * b.motor_power;
    gamma_spring = 2.0 * std::sqrt(k_spring * b.weight_mass);
    servo_kd = cfg.servo.kd < 0 ? std::sqrt(4.0 / b.motor_power) : cfg.servo.kd;

    threading.reset(dThreadingAllocateSelfThreadedImplementation());
    require(threading != nullptr, "ODE could not allocate a threading object");
    world.reset(dWorldCreate());
    dWorldSetStepThreadingImplementation(
        world.get(), dThreadingImplementationGetFunctions(threading.get()), threading.get());
    dWorldSetGravity(world.get(), 0, 0, cfg.gravity);
    if (cfg.quick_iterations > 0) dWorldSetQuickStepNumIterations(world.get(), cfg.quick_iterations);
    space.reset(dSimpleSpaceCreate(nullptr));
    dSpaceSetCleanup(space.get(), 0);
    static_space.reset(dSimpleSpaceCreate(nullptr));
    dSpaceSetCleanup(static_space.get(), 0);
    contacts.reset(dJointGroupCreate(0));

    const auto& L = cfg.layout;
    if (L.ground) static_geoms.emplace_back(dCreatePlane(static_space.get(), 0, 0, 1, 0));
    for (const auto& w : L.walls) {
      static_geoms.emplace_back(dCreateBox(static_space.get(), w.sx, w.sy, L.wall_height));
      dGeomSetPosition(static_geoms.back().get(), w.cx, w.cy, 0.5 * L.wall_height);
    }
    for (const auto& p : L.blocks) {
      BlockBody bb;
      bb.body.reset(dBodyCreate(world.get()));
      dMass m;
      dMassSetBoxTotal(&m, L.block_mass, L.block_size, L.block_size, L.block_size);
      dBodySetMass(bb.body.get(), &m);
      dBodySetPosition(bb.body.get(), p[0], p[1], 0.5 * L.block_size);
      // A block at rest is taken out of the solver until something touches
      // it (see retire_idle_blocks): four resting box contacts would
      // otherwise triple the constraint rows of every step.
      bb.geom.reset(dCreateBox(space.get(), L.block_size, L.block_size, L.block_size));
      dGeomSetBody(bb.geom.get(), bb.body.get());
      blocks.push_back(std::move(bb));
    }

    // Joint stops: the rod ends for the spring; the servo's own limits.
    const double pr = cfg.robots.front().network.p * cfg.robots.front().network.r;
    stop = cfg.actuator == Actuator::Spring ? b.radius : cfg.servo.joint_limit * pr;
    require(stop <= b.radius,
            fmt::format("servo joint stops at {} m lie outside the sphere of radius {} m", stop,
                        b.radius));

    std::size_t next_start = 0;
    robots.reserve(cfg.robots.size());
    for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
      const auto& rc = cfg.robots[i];
      std::array<double, 2> xy;
      if (rc.start) {
        xy = *rc.start;
      } else {
        require(next_start < L.starts.size(),
                fmt::format("robot {} has no start position: the environment offers {}", i + 1,
                            L.starts.size()));
        xy = L.starts[next_start++];
      }
      robots.emplace_back(rc, cfg.seed, i);
      build_robot(robots.back(), rc, xy);
    }
  }

  void build_robot(RobotBody& r, const RobotConfig& rc, std::array<double, 2> xy) {
    const auto& b = cfg.body;
    const double z = b.radius;
    r.handed.fill({1.0, 0.0, 0.0, 0.0});
    r.shell.reset(dBodyCreate(world.get()));
    dMass m;
    // LPZRobots' sphere primitive gives the shell the inertia of a solid
    // sphere (dMassSetSphere); kept so the dynamics match the original.
    dMassSetSphereTotal(&m, b.shell_mass, b.radius);
    dBodySetMass(r.shell.get(), &m);
    dBodySetPosition(r.shell.get(), xy[0], xy[1], z);
    r.shell_geom.reset(dCreateSphere(space.get(), b.radius));
    dGeomSetBody(r.shell_geom.get(), r.shell.get());
    for (int i = 0; i < 3; ++i) {
      auto& w = r.weights[static_cast<std::size_t>(i)];
      w.reset(dBodyCreate(world.get()));
      dMassSetSphereTotal(&m, b.weight_mass, b.weight_radius);
      dBodySetMass(w.get(), &m);
      dBodySetPosition(w.get(), xy[0], xy[1], z);
      auto& j = r.sliders[static_cast<std::size_t>(i)];
      j.reset(dJointCreateSlider(world.get(), nullptr));
      // body1 = weight: the slider position is then the weight's displacement
      // along the rod and a positive slider force pushes the weight that way.
      dJointAttach(j.get(), w.get(), r.shell.get());
      dJointSetSliderAxis(j.get(), i == 0, i == 1, i == 2);
      dJointSetSliderParam(j.get(), dParamLoStop, -stop);
      dJointSetSliderParam(j.get(), dParamHiStop, stop);
    }
    // The joints are made with the rods on the world axes; turning all four
    // bodies together about the vertical through the centre keeps them.
    if (rc.heading != 0.0) {
      const Quaternion q{std::cos(0.5 * rc.heading), 0.0, 0.0, std::sin(0.5 * rc.heading)};
      const auto bs = bodies(r);
      for (std::size_t j = 0; j < bs.size(); ++j) {
        dBodySetQuaternion(bs[j], q.data());
        r.handed[j] = q;
      }
    }
    for (dBodyID body : bodies(r)) {
      dBodySetLinearVel(body, rc.velocity[0], rc.velocity[1], rc.velocity[2]);
      dBodySetAngularVel(body, rc.angular_velocity[0], rc.angular_velocity[1],
                         rc.angular_velocity[2]);
    }
    r.last_xy = xy;
  }

  static std::array<dBodyID, 4> bodies(const RobotBody& r) {
    return {r.shell.get(), r.weights[0].get(), r.weights[1].get(), r.weights[2].get()};
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    // Nothing to do between static geoms and bodies at rest (auto-disabled
    // blocks): a contact would only join them to the solver again.
    if ((!ba || !dBodyIsEnabled(ba)) && (!bb || !dBodyIsEnabled(bb))) return;
    constexpr int max_contacts = 4;
    dContact c[max_contacts];
    const int n = dCollide(a, b, max_contacts, &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      auto& s = c[i].surface;
      s.mode = dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
      s.mu = self->contact.mu;
      s.slip1 = s.slip2 = self->contact.slip;
      s.soft_erp = self->contact.erp;
      s.soft_cfm = self->contact.cfm;
      dJointID j = dJointCreateContact(self->world.get(), self->contacts.get(), &c[i]);
      dJointAttach(j, ba, bb);
    }
  }

  void control_and_apply(RobotBody& r) {
    if (r.controller == Controller::Replay) replay_forces(r);
    else drive_sliders(r);
    // What follows is physics, the same for a replayed run.
    const auto& b = cfg.body;
    if (cfg.actuator == Actuator::Servo) {
      r.servo_started = true;
      for (dBodyID body : bodies(r)) {
        const V3 v = vec3(dBodyGetLinearVel(body));
        const double speed = std::sqrt(dot(v, v));
        if (speed > cfg.servo.max_speed) {
          const double s = cfg.servo.max_speed / speed;
          dBodySetLinearVel(body, s * v[0], s * v[1], s * v[2]);
        }
      }
    }
    dBodyID shell = r.shell.get();
    const dReal* w = dBodyGetAngularVel(shell);
    dBodyAddTorque(shell, -b.rolling_friction * w[0], -b.rolling_friction * w[1],
                   -b.rolling_friction * w[2]);
    if (std::abs(w[2]) > b.yaw_threshold)
      dBodyAddTorque(shell, 0, 0, -b.yaw_damping * cfg.surface.roughness * w[2]);
  }

  void replay_forces(RobotBody& r) const {
    const auto& all = *r.replay;
    if (k >= static_cast<long>(all.size()))
      throw NumericalError(fmt::format("the replayed slider forces end after {} steps, at t = "
                                       "{:.6g} s",
                                       all.size(), static_cast<double>(k) * cfg.dt));
    r.forces = all[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < 3; ++i) dJointAddSliderForce(r.sliders[i].get(), r.forces[i]);
  }

  void drive_sliders(RobotBody& r) {
    const auto& p = r.net.params();
    // Every slider read once per step, all before the first force is added.
    std::array<double, 3> xa_true{}, va{};
    const dReal* ps = dBodyGetPosition(r.shell.get());
    const dReal* vs = dBodyGetLinearVel(r.shell.get());
    for (std::size_t i = 0; i < 3; ++i) {
      const SliderReading slider = read_slider(r.weights[i].get(), ps, vs, static_cast<int>(i));
      const double xa = slider.position;
      xa_true[i] = xa;
      va[i] = slider.rate;
      r.xa_in[static_cast<int>(i)] =
          r.noise_sigma > 0 ? xa * (1.0 + r.noise_sigma * r.rng.normal()) : xa;
    }
    const bool network = r.controller == Controller::Network;
    if (network) r.net.rhs(r.s, r.xa_in, r.k1, r.rates);
    // Locals: the ODE calls below could change members for all the compiler
    // knows. The factors are the leading products of target(i)'s
    // expressions and of its rate, evaluated left to right as there.
    const double pr = p.p * p.r, rate_gain = 2.0 * p.p * p.r * p.a;
    const double kp = k_spring, gamma = gamma_spring;
    for (std::size_t i = 0; i < 3; ++i) {
      const double xa = xa_true[i];
      double xt = r.fixed_targets[i], vt = 0.0;
      if (network) {
        // The firing rate the k1 stage computed.
        const double y = r.rates[static_cast<int>(i)];
        xt = pr * (2.0 * y - 1.0);
        vt = rate_gain * y * (1.0 - y) * r.k1[static_cast<int>(i)];
      }
      double f;
      if (cfg.actuator == Actuator::Spring) {
        f = -kp * (xa - xt) - gamma * (va[i] - vt);
      } else {
        const double e = xt - xa;
        // No derivative on the first step: there is no previous error yet.
        const double de = r.servo_started ? (e - r.last_error[i]) / cfg.dt : 0.0;
        r.last_error[i] = e;
        r.integral[i] += cfg.dt * e * cfg.servo.ki;
        r.integral[i] = std::clamp(r.integral[i], -0.5, 0.5);
        f = kp * (e + std::clamp(servo_kd * de, -0.9, 0.9) + r.integral[i]);
        f = std::clamp(f, -kp, kp);
      }
      r.forces[i] = f;
    }
    for (std::size_t i = 0; i < 3; ++i) dJointAddSliderForce(r.sliders[i].get(), r.forces[i]);
  }

  void advance_network(RobotBody& r) {
    if (r.controller != Controller::Network) return;
    const double h = cfg.dt;
    if (cfg.controller_step == ControllerStep::Euler) {
      r.s += h * r.k1;
      return;
    }
    r.net.rk4_step(r.s, r.xa_in, r.k1, h);
  }

  void check(std::size_t i, const RobotBody& r) const {
    const double t = static_cast<double>(k) * cfg.dt;
    auto fail = [&](const std::string& why) {
      throw NumericalError(fmt::format("robot {} {} at t = {:.6g} s", i + 1, why, t));
    };
    if (!r.s.allFinite()) fail("network state became non-finite");
    for (dBodyID b : bodies(r)) {
      const V3 p = vec3(dBodyGetPosition(b));
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
        fail("position became non-finite");
      if (std::sqrt(dot(p, p)) > cfg.world_limit)
        fail(fmt::format("left the world (|position| > {} m)", cfg.world_limit));
    }
    if (cfg.layout.ground && dBodyGetPosition(r.shell.get())[2] < 0.0)
      fail("fell through the ground");
  }

  // A block that has stayed (nearly) still for block_idle_steps steps leaves
  // the solver; ODE puts it back as soon as a contact joins it to a moving
  // body. ODE has this built in, but keeps its counters where they cannot be
  // read or set, and a snapshot has to hold them.
  void retire_idle_blocks() {
    for (auto& bl : blocks) {
      dBodyID b = bl.body.get();
      if (!dBodyIsEnabled(b)) {
        bl.idle_steps = 0;
        continue;
      }
      const V3 v = vec3(dBodyGetLinearVel(b)), w = vec3(dBodyGetAngularVel(b));
      if (dot(v, v) <= cfg.block_idle_speed2 && dot(w, w) <= cfg.block_idle_spin2) {
        if (++bl.idle_steps >= cfg.block_idle_steps) {
          dBodyDisable(b);
          bl.idle_steps = 0;
        }
      } else {
        bl.idle_steps = 0;
      }
    }
  }

  dGeomID moving_geom(int index) const {
    const int n = static_cast<int>(robots.size());
    return index < n ? robots[static_cast<std::size_t>(index)].shell_geom.get()
                     : blocks[static_cast<std::size_t>(index - n)].geom.get();
  }

  void step() {
    for (auto& r : robots) control_and_apply(r);
    dSpaceCollide(space.get(), this, &Impl::near_callback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(space.get()),
                   reinterpret_cast<dGeomID>(static_space.get()), this, &Impl::near_callback);
    const long before = ode::messages();
    if (cfg.quick_iterations > 0) dWorldQuickStep(world.get(), cfg.dt);
    else dWorldStep(world.get(), cfg.dt);
    solver_messages += ode::messages() - before;
    dJointGroupEmpty(contacts.get());
    ++k;
    // Bodies that moved in this step (every enabled one) are renormalised;
    // disabled ones kept their orientation and stay untouched, so their
    // geoms stay where they are in the collision space.
    for (auto& r : robots) {
      const auto bs = bodies(r);
      for (std::size_t j = 0; j < bs.size(); ++j) renormalise(bs[j], r.handed[j]);
    }
    for (auto& bl : blocks)
      if (dBodyIsEnabled(bl.body.get())) renormalise(bl.body.get(), bl.handed);
    retire_idle_blocks();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      auto& r = robots[i];
      advance_network(r);
      check(i, r);
      const dReal* p = dBodyGetPosition(r.shell.get());
      r.path += std::hypot(p[0] - r.last_xy[0], p[1] - r.last_xy[1]);
      r.last_xy = {p[0], p[1]};
    }
  }
};

World::World(WorldConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step() { impl_->step(); }
double World::time() const { return static_cast<double>(impl_->k) * impl_->cfg.dt; }
long World::steps() const { return impl_->k; }
long World::solver_messages() const { return impl_->solver_messages; }
int World::robot_count() const { return static_cast<int>(impl_->robots.size()); }
const WorldConfig& World::config() const { return impl_->cfg; }

std::array<double, 3> World::slider_forces(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).forces;
}

double World::path_length(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).path;
}

RobotState World::robot(int i) const {
  const auto& r = impl_->robots.at(static_cast<std::size_t>(i));
  RobotState st;
  dBodyID shell = r.shell.get();
  st.position = vec3(dBodyGetPosition(shell));
  st.velocity = vec3(dBodyGetLinearVel(shell));
  st.angular_velocity = vec3(dBodyGetAngularVel(shell));
  const dReal* q = dBodyGetQuaternion(shell);
  st.quaternion = {q[0], q[1], q[2], q[3]};
  for (int j = 0; j < 3; ++j) {
    dJointID s = r.sliders[static_cast<std::size_t>(j)].get();
    st.xa[static_cast<std::size_t>(j)] = dJointGetSliderPosition(s);
    st.xa_rate[static_cast<std::size_t>(j)] = dJointGetSliderPositionRate(s);
    st.xt[static_cast<std::size_t>(j)] = r.target(j);
  }
  st.network = r.s;
  return st;
}

void World::set_network_parameters(int i, const StspParameters& p) {
  auto& r = impl_->robots.at(static_cast<std::size_t>(i));
  const auto& old = r.net.params();
  p.validate();
  if (!(p.n == old.n && p.p == old.p && p.r == old.r))
    throw InputError(fmt::format(
        "robot {}: n, p and r are tied to the body and cannot change in a run", i + 1));
  r.net.mutable_params() = p;
}

const StspParameters& World::network_parameters(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).net.params();
}

std::string World::noise_generator() { return Random::generator_name(); }

namespace {

BodySnapshot body_snapshot(dBodyID b, const Quaternion& handed) {
  BodySnapshot s;
  s.position = vec3(dBodyGetPosition(b));
  s.velocity = vec3(dBodyGetLinearVel(b));
  s.angular_velocity = vec3(dBodyGetAngularVel(b));
  s.quaternion = handed;
  return s;
}

bool finite(const BodySnapshot& s) {
  auto ok = [](const auto& a) {
    return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
  };
  return ok(s.position) && ok(s.velocity) && ok(s.angular_velocity) && ok(s.quaternion);
}

void set_body(dBodyID b, const BodySnapshot& s, Quaternion& handed, const std::string& what) {
  require(finite(s), fmt::format("{}: a value is not finite", what));
  const auto& q = s.quaternion;
  require(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0.5,
          fmt::format("{}: the quaternion is not a rotation", what));
  dBodySetPosition(b, s.position[0], s.position[1], s.position[2]);
  dBodySetQuaternion(b, q.data());
  handed = q;
  dBodySetLinearVel(b, s.velocity[0], s.velocity[1], s.velocity[2]);
  dBodySetAngularVel(b, s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2]);
}

}  // namespace

WorldSnapshot World::snapshot() const {
  const auto& I = *impl_;
  WorldSnapshot s;
  s.steps = I.k;
  s.solver_messages = I.solver_messages;
  for (const auto& r : I.robots) {
    RobotSnapshot rs;
    rs.network = r.s;
    rs.shell = body_snapshot(r.shell.get(), r.handed[0]);
    for (std::size_t j = 0; j < 3; ++j) {
      rs.weights[j] = body_snapshot(r.weights[j].get(), r.handed[j + 1]);
      rs.slider_position[j] = dJointGetSliderPosition(r.sliders[j].get());
      rs.slider_rate[j] = dJointGetSliderPositionRate(r.sliders[j].get());
    }
    rs.servo_integral = r.integral;
    rs.servo_last_error = r.last_error;
    rs.servo_started = r.servo_started;
    rs.path = r.path;
    rs.last_xy = r.last_xy;
    rs.noise_state = r.rng.state();
    s.robots.push_back(std::move(rs));
  }
  for (const auto& b : I.blocks)
    s.blocks.push_back({body_snapshot(b.body.get(), b.handed), dBodyIsEnabled(b.body.get()) != 0,
                        b.idle_steps});
  const int n = dSpaceGetNumGeoms(I.space.get());
  for (int g = 0; g < n; ++g) {
    dGeomID geom = dSpaceGetGeom(I.space.get(), g);
    for (int idx = 0; idx < n; ++idx)
      if (I.moving_geom(idx) == geom) s.collision_order.push_back(idx);
  }
  return s;
}

void World::restore(const WorldSnapshot& s) {
  auto& I = *impl_;
  require(s.robots.size() == I.robots.size(),
          fmt::format("the state has {} robots, the world {}", s.robots.size(), I.robots.size()));
  require(s.blocks.size() == I.blocks.size(),
          fmt::format("the state has {} blocks, the world {}", s.blocks.size(), I.blocks.size()));
  require(s.steps >= 0, fmt::format("step count {} must be >= 0", s.steps));
  const std::size_t moving = I.robots.size() + I.blocks.size();
  std::vector<int> seen(moving, 0);
  bool permutation = s.collision_order.size() == moving;
  for (int idx : s.collision_order)
    permutation = permutation && idx >= 0 && static_cast<std::size_t>(idx) < moving &&
                  ++seen[static_cast<std::size_t>(idx)] == 1;
  require(permutation, fmt::format("collision order is not a permutation of the {} moving bodies",
                                   moving));
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& rs = s.robots[i];
    auto& r = I.robots[i];
    const std::string who = fmt::format("robot {}", i + 1);
    require(rs.network.size() == 9 && rs.network.allFinite(),
            fmt::format("{}: the network state must be 9 finite values", who));
    set_body(r.shell.get(), rs.shell, r.handed[0], who + " shell");
    for (std::size_t j = 0; j < 3; ++j)
      set_body(r.weights[j].get(), rs.weights[j], r.handed[j + 1],
               fmt::format("{} weight {}", who, j + 1));
    r.s = rs.network;
    r.integral = rs.servo_integral;
    r.last_error = rs.servo_last_error;
    r.servo_started = rs.servo_started;
    r.path = rs.path;
    r.last_xy = rs.last_xy;
    try {
      r.rng.set_state(rs.noise_state);
    } catch (const std::invalid_argument&) {
      throw InputError(fmt::format("noise generator state is not a state of {}",
                                   Random::generator_name()));
    }
    for (std::size_t j = 0; j < 3; ++j) {
      const double x = dJointGetSliderPosition(r.sliders[j].get());
      const double v = dJointGetSliderPositionRate(r.sliders[j].get());
      require(std::abs(x - rs.slider_position[j]) <= 1e-9 &&
                  std::abs(v - rs.slider_rate[j]) <= 1e-9,
              fmt::format("{}: slider {} position and rate ({}, {}) disagree with the bodies "
                          "({}, {})",
                          who, j + 1, rs.slider_position[j], rs.slider_rate[j], x, v));
    }
  }
  for (std::size_t b = 0; b < s.blocks.size(); ++b) {
    auto& bl = I.blocks[b];
    set_body(bl.body.get(), s.blocks[b].body, bl.handed, fmt::format("block {}", b + 1));
    if (s.blocks[b].enabled) dBodyEnable(bl.body.get());
    else dBodyDisable(bl.body.get());
    bl.idle_steps = s.blocks[b].idle_steps;
  }
  // Each geom re-added goes to the front of ODE's list: adding them in
  // reverse gives the saved order.
  for (auto it = s.collision_order.rbegin(); it != s.collision_order.rend(); ++it) {
    dGeomID g = I.moving_geom(*it);
    dSpaceRemove(I.space.get(), g);
    dSpaceAdd(I.space.get(), g);
  }
  I.k = s.steps;
  I.solver_messages = s.solver_messages;
}

std::vector<std::array<double, 3>> World::block_positions() const {
  std::vector<std::array<double, 3>> out;
  for (const auto& b : impl_->blocks) out.push_back(vec3(dBodyGetPosition(b.body.get())));
  return out;
}

Diagnostics World::diagnostics() const {
  const auto& I = *impl_;
  Diagnostics d;
  double mass = 0.0;
  double robot_ke = 0.0;
  auto add_body = [&](dBodyID b, bool robot_part) {
    dMass m;
    dBodyGetMass(b, &m);
    const V3 v = vec3(dBodyGetLinearVel(b)), w = vec3(dBodyGetAngularVel(b));
    const V3 p = vec3(dBodyGetPosition(b));
    // Rotational energy ½ ω_bᵀ I_b ω_b with ω in body coordinates.
    dVector3 wb;
    dBodyVectorFromWorld(b, w[0], w[1], w[2], wb);
    double rot = 0.0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rot += wb[r] * m.I[4 * r + c] * wb[c];
    const double ke = 0.5 * m.mass * dot(v, v) + 0.5 * rot;
    d.kinetic_energy += ke;
    d.potential_energy += -m.mass * I.cfg.gravity * p[2];
    if (robot_part) {
      robot_ke += ke;
      for (int c = 0; c < 3; ++c) {
        d.momentum[static_cast<std::size_t>(c)] += m.mass * v[static_cast<std::size_t>(c)];
        d.centre_of_mass[static_cast<std::size_t>(c)] += m.mass * p[static_cast<std::size_t>(c)];
      }
      mass += m.mass;
    }
  };
  for (const auto& r : I.robots) {
    robot_ke = 0.0;
    double robot_err = 0.0;
    for (dBodyID b : Impl::bodies(r)) add_body(b, true);
    const V3 c = vec3(dBodyGetPosition(r.shell.get()));
    const dReal* rs = dBodyGetRotation(r.shell.get());
    for (int i = 0; i < 3; ++i) {
      dBodyID w = r.weights[static_cast<std::size_t>(i)].get();
      const V3 p = vec3(dBodyGetPosition(w));
      const V3 a = body_axis(r.shell.get(), i);
      const V3 off{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      const double along = dot(off, a);
      const V3 perp{off[0] - along * a[0], off[1] - along * a[1], off[2] - along * a[2]};
      const SliderReading reading = read_slider(w, dBodyGetPosition(r.shell.get()),
                                                dBodyGetLinearVel(r.shell.get()), i);
      dJointID joint = r.sliders[static_cast<std::size_t>(i)].get();
      // A NaN difference counts as an infinite error: std::max would drop it.
      for (const double e : {std::abs(reading.position - dJointGetSliderPosition(joint)),
                             std::abs(reading.rate - dJointGetSliderPositionRate(joint))})
        d.slider_reading_error = std::isnan(e) ? std::numeric_limits<double>::infinity()
                                               : std::max(d.slider_reading_error, e);
      const dReal* rw = dBodyGetRotation(w);
      double rot_err = 0.0;
      for (int e = 0; e < 12; ++e) rot_err = std::max(rot_err, std::abs(rw[e] - rs[e]));
      robot_err = std::max(robot_err, std::sqrt(dot(perp, perp)) + rot_err);
      if (I.cfg.actuator == Actuator::Spring) {
        const double e = along - r.target(i);
        d.potential_energy += 0.5 * I.k_spring * e * e;
      }
    }
    d.slider_error = std::max(d.slider_error, robot_err);
    d.robot_kinetic_energy.push_back(robot_ke);
    d.robot_slider_error.push_back(robot_err);
  }
  for (const auto& b : I.blocks) add_body(b.body.get(), false);
  for (auto& c : d.centre_of_mass) c /= mass;
  return d;
}

}  // namespace stsp::robot
