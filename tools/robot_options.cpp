// The option declarations of `stsp robot`.
#include "robot_options.hpp"

namespace stsp::cli {

void add_robot_options(CLI::App& sub, RobotOptions& o) {
  o.model.add_to(sub, true);
  o.output.add_to(sub);
  sub.add_option("--t-end", o.t_end, "simulated time [s]")->capture_default_str();
  sub.add_option("--dt", o.dt, "physics and controller step [s]")->capture_default_str();
  sub.add_option("--sample", o.sample,
                 "sampling interval of the series and of the statistics [s] (a multiple of --dt)")
      ->capture_default_str();
  sub.add_option("--transient", o.transient,
                 "time discarded before the statistics [s] (default: a tenth of --t-end; with "
                 "a ramp, the ramp and a tenth of the rest)");
  sub.add_option("--msd-tau-min", o.tau_min,
                 "smallest lag of the MSD fit [s] (default 10, or a 40th of the window if less)");
  sub.add_option("--msd-tau-max", o.tau_max,
                 "largest lag of the MSD fit [s] (default: a quarter of the analysed window)");
  sub.add_option("--series", o.series,
                 "write the time series of the run to this file (- for standard output)");
  sub.add_option("--environment", o.environment,
                 "open (ground), air (no ground, gravity 0), arena (walls), maze (text map)")
      ->capture_default_str();
  sub.add_option("--map", o.map, "maze map file (default: data/maze.txt)");
  sub.add_option("--cell", o.cell, "maze cell size [m]")->capture_default_str();
  sub.add_option("--arena-width", o.arena_width, "arena size along x [m]")
      ->capture_default_str();
  sub.add_option("--arena-height", o.arena_height, "arena size along y [m]")
      ->capture_default_str();
  sub.add_option("--blocks", o.blocks, "movable blocks in the arena")->capture_default_str();
  sub.add_option("--robots", o.robots,
                 "robots in the world (they collide with each other; open ground: 1.5 m apart "
                 "along x, arena: a grid 1 m apart)")
      ->capture_default_str();
  sub.add_option("--gravity", o.gravity, "z component of gravity [m/s^2] (default -9.81; air: 0)");
  sub.add_option("--actuator", o.actuator,
                 "spring (the paper's damped spring) or servo (LPZRobots' clipped PID)")
      ->capture_default_str();
  sub.add_option("--servo-kd", o.servo_kd,
                 "servo D gain relative to the P gain [s] (default sqrt(4 / 120): critical)");
  sub.add_option("--servo-ki", o.servo_ki, "servo I gain relative to the P gain [1/s]")
      ->capture_default_str();
  sub.add_option("--noise", o.noise, "relative sensor noise sigma: x^a (1 + N(0, sigma))")
      ->capture_default_str();
  add_seed_option(sub, o.seed, "the noise, of the block positions and of the --starts");
  o.progress.add_to(sub);
  sub.add_option("--controller-step", o.controller_step,
                 "network step over one physics step: rk4 or euler")
      ->capture_default_str();
  sub.add_option("--quick-step", o.quick,
                 "use ODE's iterative solver with this many iterations (0: direct dWorldStep)")
      ->capture_default_str();
  sub.add_option("--world-limit", o.world_limit,
                 "a body farther than this from the origin has left the world [m]")
      ->capture_default_str();
  sub.add_option("--x0", o.x0,
                 "network start x1,x2,x3,u1,u2,u3,phi1,phi2,phi3 (once for all robots or "
                 "once per robot; default: x = 0, u = 1, phi = 0.2, 0.55, 0.9)");
  sub.add_option("--heading", o.heading,
                 "initial rotation of the robot about the vertical [rad] (one value for all "
                 "robots, or a comma-separated value per robot)");
  sub.add_option("--position", o.position,
                 "start x,y [m] (once for all robots or once per robot; default: the "
                 "environment's starts)");
  sub.add_option("--velocity", o.velocity,
                 "initial velocity vx,vy,vz of shell and weights [m/s] (once, or per robot)");
  sub.add_option("--spin", o.spin,
                 "initial angular velocity wx,wy,wz of shell and weights [rad/s] (once, or per "
                 "robot)");
  sub.add_option("--save-state", o.save_state,
                 "write the complete state at the end to this JSON file (one preset)");
  sub.add_option("--load-state", o.load_state,
                 "start from a state written by --save-state; --t-end counts from its time");
  sub.add_flag("--lyapunov", o.lyapunov,
               "the closed loop's largest Lyapunov exponent over the analysed window (Benettin, "
               "two copies of the world; columns lyap_max, lyap_max_se [1/s])");
  sub.add_option("--lyapunov-interval", o.lyapunov_interval,
                 "renormalisation interval of --lyapunov [s] (a multiple of --dt)")
      ->capture_default_str();
  sub.add_option("--lyapunov-d0", o.lyapunov_d0,
                 "separation of the two copies, in the dimensionless norm of docs/robot-modes.md")
      ->capture_default_str();
  sub.add_option("--starts", o.starts,
                 "K > 0: K seeded random starts (network state and heading), one row per "
                 "distinct embodied mode with how many starts reached it and one that does");
  sub.add_option("--threads", o.threads, "threads for --starts (results do not depend on it)")
      ->capture_default_str();
  sub.add_option("--ramp-from", o.ramp_from,
                 "W0,Z0: start at (w0, z0) = (W0, Z0) and move linearly to the set's values "
                 "over --ramp-time, then measure (the default transient starts after it)");
  sub.add_option("--ramp-time", o.ramp_time, "duration of the --ramp-from ramp [s]");
  sub.add_option("--noise-ramp", o.noise_ramp,
                 "lo:hi:N: after the run of --t-end, raise sigma through N levels, each held "
                 "--hold s with the state carried over; one row per level, the critical sigma "
                 "on stderr");
  sub.add_option("--hold", o.hold,
                 "time each --noise-ramp level is held [s]; its second half is classified")
      ->capture_default_str();
  sub.add_flag("--explain", o.explain, "print each row's mode with the numbers behind it");
  sub.add_flag("--compare", o.compare,
               "isolated network vs robot in air vs robot on the ground: periods, waveforms");
}

}  // namespace stsp::cli
