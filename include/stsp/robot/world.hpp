#pragma once
// The closed loop of the paper: sphere robots on ODE (Open Dynamics Engine),
// each driven by a three-neuron STSP network (OpenNetwork) that senses the
// positions of the three weights sliding on the robot's internal rods.
//
// One World step, of length dt, does in this order, for every robot:
//   1. read the slider positions x^a_i and rates (the sensors; the network
//      input is x^a_i (1 + Δ), Δ ~ N(0, σ), the actuator sees the true x^a_i);
//   2. targets x^t_i = pR (2 y(x_i) - 1) and their rates from the network state;
//   3. actuator force along each slider (the damped spring of the paper or the
//      clipped PID servo), rolling-friction torque and yaw damping on the shell;
// then collisions and one dWorldStep of the whole world, then every network
// is advanced by dt with its sensed input held over the step (sample and
// hold, as a controller stepped once per control interval sees it).
//
// Nothing depends on wall-clock time or threads, so the same configuration
// and seed give bit-identical trajectories.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"
#include "stsp/robot/environment.hpp"
#include "stsp/model/stsp_network.hpp"

namespace stsp::robot {

enum class Actuator { Spring, Servo };
Actuator parse_actuator(const std::string& name);  // spring, servo
std::string actuator_name(Actuator a);

// How the network is advanced over one physics step with its input held:
// classical RK4 (default: the network's own ODE then contributes an O(dt^4)
// error, so what remains is the O(dt) of sample-and-hold and of the physics'
// semi-implicit Euler), or explicit Euler (one right-hand side per step, as a
// discrete-map controller would do). Both cost far less than a physics step.
enum class ControllerStep { Rk4, Euler };
ControllerStep parse_controller_step(const std::string& name);  // rk4, euler
std::string controller_step_name(ControllerStep s);

struct BodyParameters {
  double shell_mass = 1.0;      // M [kg]
  double radius = 0.25;         // R [m]: diameter 0.5 m
  double weight_mass = 1.0;     // m [kg], each of the three
  double weight_radius = 0.05;  // only for the weights' own inertia: they have no collision shape
  double motor_power = 120.0;   // k = m * motor_power [N/m]
  double rolling_friction = 0.3;  // torque -c ω on the shell [N m s]
  double yaw_damping = 0.05;      // torque -c roughness ω_z when |ω_z| > threshold
  double yaw_threshold = 0.2;     // [1/s]
  void validate() const;
};

// One material; two of them are mixed into ODE's contact parameters as the
// original simulator (LPZRobots) does, see MODEL.md.
struct Surface {
  double roughness = 0.8, slip = 0.01, hardness = 40.0, elasticity = 0.5;
  void validate() const;
};

// ODE contact parameters for two surfaces touching, with step dt.
struct ContactParameters {
  double mu, slip, erp, cfm;
};
ContactParameters mix_surfaces(const Surface& a, const Surface& b, double dt);

// The original simulator's clipped PID servo (LPZRobots' SliderServo as its
// sphere robot configures it): with the error e = x^t - x^a,
//   F = kp (e + clip(kd de/dt, ±0.9) + clip(ki ∫e dt, ±0.5)),  |F| <= kp,
// kp = m * motor_power, de/dt a backward difference over one step (the
// derivative is taken of the error, so it includes the target's motion), the
// joint stops at ± joint_limit * pR and the speed of the shell and of the
// weights capped at max_speed. The default kd = sqrt(4 / motor_power) makes
// kp kd = 2 sqrt(k m), the critical damping of the paper's spring.
struct ServoParameters {
  double kd = -1.0;  // relative D gain [s]; negative: sqrt(4 / motor_power)
  double ki = 0.0;   // relative I gain [1/s]
  double joint_limit = 1.3;  // stops at ± joint_limit * pR
  double max_speed = 10.0;   // [m/s]
  void validate() const;
};

enum class Controller {
  Network,  // the STSP network sets the targets (the closed loop)
  Fixed,    // targets held at fixed_targets (controller off, for physics checks)
  // The slider forces of every step taken from replay_forces: with the forces
  // World::slider_forces() recorded in a run, the same physics without the
  // network or the sensors, bit for bit (the baseline of the loop's cost).
  Replay,
};

struct RobotConfig {
  StspParameters network;  // n must be 3: one neuron per rod
  Controller controller = Controller::Network;
  std::array<double, 3> fixed_targets{0.0, 0.0, 0.0};
  Vec initial_network;  // empty: the network's default start
  std::optional<std::array<double, 2>> start;  // empty: the layout's next start
  // Initial rotation of the whole robot about the vertical [rad]: the rods
  // (body axes 1, 2) point at heading and heading + π/2 in the plane.
  double heading = 0.0;
  std::array<double, 3> velocity{0.0, 0.0, 0.0};          // initial, of shell and weights [m/s]
  std::array<double, 3> angular_velocity{0.0, 0.0, 0.0};  // initial, of shell and weights [rad/s]
  double noise_sigma = 0.0;  // relative sensor noise σ
  // Controller::Replay: the forces of step k (from 0) on the three sliders;
  // shared, so that configurations stay cheap to copy.
  std::shared_ptr<const std::vector<std::array<double, 3>>> replay_forces;
};

struct WorldConfig {
  double dt = 0.001;       // physics and controller step [s]
  double gravity = -9.81;  // z component [m/s^2]
  Layout layout = open_layout(true);
  Actuator actuator = Actuator::Spring;
  ServoParameters servo;
  BodyParameters body;
  Surface surface;  // every object is made of it
  ControllerStep controller_step = ControllerStep::Rk4;
  // Robot i's sensor noise is stream {i} of this seed (stsp/core/random.hpp),
  // so a noisy run repeats bit for bit on every platform.
  std::uint64_t seed = 1;
  // Blocks at rest leave the solver until something touches them: a block
  // whose squared speed and squared angular speed stay at or below these
  // [m²/s², 1/s²] for block_idle_steps steps is disabled (ODE's defaults).
  double block_idle_speed2 = 0.01, block_idle_spin2 = 0.01;
  int block_idle_steps = 10;
  std::vector<RobotConfig> robots{RobotConfig{}};
  double world_limit = 1e4;  // [m]: a body farther from the origin has left the world
  // ODE's iterative solver (dWorldQuickStep, SOR with this many iterations)
  // instead of the default direct one (dWorldStep); 0: direct.
  int quick_iterations = 0;
  void validate() const;     // throws InputError naming the bad value
};

struct RobotState {
  std::array<double, 3> position{}, velocity{}, angular_velocity{};
  std::array<double, 4> quaternion{};  // w, x, y, z
  std::array<double, 3> xa{}, xt{};    // true slider positions and targets [m]
  std::array<double, 3> xa_rate{};
  Vec network;  // x_1..3, u_1..3, phi_1..3
};

// Checks of the physics that must stay bounded in every run.
struct Diagnostics {
  double kinetic_energy = 0;    // all bodies, translation and rotation [J]
  double potential_energy = 0;  // gravity plus, for the spring actuator, the springs [J]
  std::array<double, 3> momentum{};         // total linear momentum of the robots [kg m/s]
  std::array<double, 3> centre_of_mass{};   // of the robots (shells and weights)
  double slider_error = 0;  // largest weight offset off its rod plus rotation mismatch
  // Largest difference between the sliders' positions and rates as the
  // controller reads them (from the bodies' states) and as ODE's joint
  // getters give them [m, m/s]: 0 when they agree bit for bit.
  double slider_reading_error = 0;
  // The same per robot: kinetic energy of its shell and weights [J], its
  // largest slider error.
  std::vector<double> robot_kinetic_energy, robot_slider_error;
};

// The complete dynamical state of a World: with the configuration it was
// made from, everything that determines the steps to come. A World restored
// from a snapshot continues bit for bit as the one it was taken from.
struct BodySnapshot {
  std::array<double, 3> position{}, velocity{}, angular_velocity{};
  // w, x, y, z as last handed to ODE, which normalises a quaternion when it
  // is set; the World renormalises every moving body after each step, so
  // that setting this value again reproduces ODE's orientation exactly.
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};
};

struct RobotSnapshot {
  Vec network;  // x_1..3, u_1..3, phi_1..3
  BodySnapshot shell;
  std::array<BodySnapshot, 3> weights;
  // Derived from the bodies; a restore checks that they agree.
  std::array<double, 3> slider_position{}, slider_rate{};
  // The servo's memory: its integral, its last error and whether it has one.
  std::array<double, 3> servo_integral{}, servo_last_error{};
  bool servo_started = false;
  double path = 0;                     // path length so far [m]
  std::array<double, 2> last_xy{};     // shell centre at the last step
  std::string noise_state;             // the noise generator's state, as text
};

struct BlockSnapshot {
  BodySnapshot body;
  bool enabled = true;  // false: at rest and out of the solver
  int idle_steps = 0;   // consecutive steps at rest so far
};

struct WorldSnapshot {
  long steps = 0;
  long solver_messages = 0;
  std::vector<RobotSnapshot> robots;
  std::vector<BlockSnapshot> blocks;
  // Order of the moving geoms (robots 0..N-1, then blocks) in ODE's collision
  // space: it sets the order of the contacts and so the solver's round-off.
  std::vector<int> collision_order;
};

class World {
 public:
  explicit World(WorldConfig config);  // validates; throws InputError
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One step of length dt. Throws NumericalError naming the time, robot and
  // cause when the simulation blows up (non-finite state, a body beyond
  // world_limit, a robot through the ground).
  void step();
  double time() const;  // steps() * dt, without accumulated rounding
  long steps() const;
  // Recoverable complaints of ODE's solver during this world's steps (e.g.
  // "LCP internal error" at degenerate contacts); ODE carries on after them.
  long solver_messages() const;
  int robot_count() const;
  RobotState robot(int i) const;
  // Length of the path of robot i's centre in the ground plane, summed over
  // every physics step.
  double path_length(int i) const;
  // The forces robot i's sliders were driven with in the last step (zero
  // before the first), as Controller::Replay takes them.
  std::array<double, 3> slider_forces(int i) const;
  std::vector<std::array<double, 3>> block_positions() const;
  Diagnostics diagnostics() const;
  const WorldConfig& config() const;

  // Replaces robot i's network parameters while the world runs (a ramp, a
  // continuation in (w0, z0)). The body ties n, p and r: they must not change.
  void set_network_parameters(int i, const StspParameters& p);
  const StspParameters& network_parameters(int i) const;

  WorldSnapshot snapshot() const;
  // Sets every body, network, servo and noise generator from `s`, taken from
  // a World of the same configuration (see state.hpp for the check); throws
  // InputError naming what does not fit (counts, sizes, non-finite values,
  // sliders that disagree with the bodies); a World that threw is to be
  // discarded.
  void restore(const WorldSnapshot& s);
  // Name of the noise generator whose state RobotSnapshot::noise_state holds.
  static std::string noise_generator();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stsp::robot
