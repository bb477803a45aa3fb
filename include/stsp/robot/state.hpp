#pragma once
// A World's complete state as a JSON document, so that a run can stop and
// go on later, or elsewhere, bit for bit: run T, save, load into a fresh
// World of the same configuration, run T equals a run of 2T.
//
// The document holds
//   "format": "stsp robot state", "version": 1,
//   "world": what a state needs of the World it is loaded into: robots,
//       step, actuator, ground, walls, blocks, body geometry (compared
//       field by field; a mismatch is refused, naming the field);
//   "parameters": the rest of the configuration it was saved from, for the
//       reader (network parameters, noise, gravity, ...); a World with other
//       values here may load the state: that is a continuation;
//   "time_s", "steps", "solver_messages", "collision_order";
//   "robots": per robot its network state, shell and weights (position,
//       orientation quaternion w,x,y,z, velocity, angular velocity), slider
//       positions and rates, servo memory, path length, noise generator
//       (its name and its state as text);
//   "blocks": per block its body, whether it is in the solver, its rest count.
// Numbers are written in the shortest form that reads back to the same
// double. Nothing else is accepted: a missing, extra or ill-typed field is an
// InputError naming the file and the field.
#include <filesystem>
#include <string>

#include "stsp/robot/world.hpp"

namespace stsp::robot {

inline constexpr int state_format_version = 1;

// The state of `world` as a JSON text.
std::string state_json(const World& world);

// Restores `world` from a text written by state_json. `source` names the text
// in error messages. Throws InputError (one line, naming source and field)
// for another format or version, another world, or a wrong field; the world
// is then to be discarded.
void restore_state_json(World& world, const std::string& text, const std::string& source);

// The same through a file; the file is written whole or not at all.
void save_state(const World& world, const std::filesystem::path& path);
void load_state(World& world, const std::filesystem::path& path);

}  // namespace stsp::robot
