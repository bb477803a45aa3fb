#pragma once
// The embodied mode of a run, named as the paper names them, with the
// evidence behind the name.
//
// The robot on open ground has two exact symmetries, translations in the
// plane and rotations about the vertical, so a regular mode is a relative
// periodic orbit: after one period the network, weights and body return,
// and the robot has moved by a rigid motion, a turn Δθ and a displacement d.
// The rule (mode_rule() prints it with its numbers):
//   rest   the weights move by less than a thousandth of their target range
//          and the robot by less than a thousandth of its radius;
//   periodic when the network's returns to a Poincaré section repeat after
//          k <= 6 returns to within `periodic` of the orbit's size (plus the
//          spread sensor noise of relative size σ adds, noise_gain σ):
//     snake  the heading turns by less than a right angle over the whole
//            window (a wider circle cannot be told from a line in it);
//     circle the path stays within (1 ± annulus) of its mean distance from
//            the centre of the rigid motion;
//     torus  loops that swing in and out around that centre: the pattern
//            precesses by Δθ per period (a torus in the phase space that
//            includes position and heading; the paper's sun and star shapes);
//   otherwise the returns form a curve or a cloud:
//     chaos  the return map stretches nearest returns apart (mean log ratio
//            above `stretch`; with a closed-loop Lyapunov exponent, λ > 0
//            too), or λ is positive beyond three standard errors;
//     torus  an invariant curve, which the return map only rotates;
//   other  too few returns, a robot that oscillates in place or has no
//          ground, or λ < -3 SE without a period (a transient).
// The weights' symmetry: Z3 when all three have the same mean, amplitude
// and up-time and are shifted by thirds of the period; 2+1 when exactly two
// agree; none otherwise.
#include <array>
#include <optional>
#include <string>

#include "stsp/robot/summary.hpp"
#include "stsp/signal/returns.hpp"

namespace stsp::robot {

enum class Mode { Rest, Circle, Torus, Snake, Chaos, Other };
std::string mode_name(Mode m);  // rest, circle, torus, snake, chaos, other

enum class WeightSymmetry { Z3, TwoPlusOne, None };
std::string symmetry_name(WeightSymmetry s);  // Z3, 2+1, none

// Thresholds, each argued in mode_rule() from the dynamics and the numerics.
struct ModeThresholds {
  double rest = 1e-3;        // of the target range 2pR and of the radius R
  double periodic = 1e-3;    // return spread, in units of the orbit's size
  double noise_gain = 0.2;   // added return spread per unit of sensor noise σ
  double straight_turn = 1.5707963267948966;  // [rad] over the window
  double annulus = 0.5;      // circle: distance from the centre within 1 ± this
  double stretch = 0.4054651081081644;        // ln 1.5 per return
  double alike_periodic = 0.01;  // weights alike: means and amplitudes within
                                 // this of 2pR, up-times within this
  double alike = 0.05;           // the same for a mode that is not periodic
  double third = 0.02;           // Z3: shifts within this of 1/3 and 2/3
  int max_k = 6;                 // returns per period looked for
};

struct WeightStats {
  double mean = 0, amplitude = 0;  // [m]; amplitude: max - min
  double period = 0;               // from its upward crossings [s] (NaN: none)
  double uptime = 0;               // fraction of the time above its mean
};

struct ModeContext {
  double radius = 0.25;        // robot radius R [m]
  double target_range = 0.25;  // 2pR [m]
  double noise_sigma = 0;      // relative sensor noise of the run
  bool ground = true;          // false: suspended, no locomotion to name
  std::optional<double> lyapunov, lyapunov_se;  // closed-loop exponent [1/s], when measured
};

// The context of robot i of a world of configuration c (its size, target
// range, noise and whether there is ground), without a Lyapunov exponent.
ModeContext mode_context(const WorldConfig& c, int robot);

struct ModeResult {
  Mode mode = Mode::Other;
  WeightSymmetry symmetry = WeightSymmetry::None;
  std::string reason;  // the numbers the rule decided on
  std::array<WeightStats, 3> weights;
  // Best cyclic shift of weight j onto weight i, as a fraction of the
  // period, for the pairs (1,2), (2,3), (1,3); NaN unless periodic.
  std::array<double, 3> shift{NAN, NAN, NAN};
  int section_neuron = 0;  // 1..3: the network x_i whose crossings define the section
  signal::ReturnStatistics returns;
  double period = NAN;  // of the mode [s]
  // Rigid motion per period (periodic modes): heading turn [rad] and
  // displacement [m]; the turn accumulated over the window [rad].
  double turn_per_period = NAN, displacement_per_period = NAN, total_turn = NAN;
  // Centre of the rigid motion and the path's distance from it: mean [m],
  // smallest and largest over the mean.
  std::array<double, 2> centre{NAN, NAN};
  double radius = NAN, inner = NAN, outer = NAN;
};

// Classifies the part of `track` after the time `transient`.
ModeResult classify_mode(const Track& track, double transient, const ModeContext& context,
                         const ModeThresholds& thresholds = {});

// The rule with its thresholds and why they are what they are, for stderr
// and the docs.
std::string mode_rule(const ModeThresholds& thresholds = {});

}  // namespace stsp::robot
