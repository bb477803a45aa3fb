#pragma once
// What surrounds the robots: the ground (or none, for the robot suspended in
// air), static walls and movable blocks, as plain geometry. The physics world
// (world.hpp) turns a Layout into ODE geoms.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace stsp::robot {

enum class EnvironmentKind { Open, Air, Arena, Maze };
EnvironmentKind parse_environment(const std::string& name);  // open, air, arena, maze
std::string environment_name(EnvironmentKind k);

// An axis-aligned static box standing on the ground.
struct Wall {
  double cx = 0, cy = 0;  // centre in the plane [m]
  double sx = 0, sy = 0;  // extent along x and y [m]
};

struct Layout {
  bool ground = true;  // false: no ground plane (the robot in air)
  double wall_height = 0.5;
  double block_size = 0.3;  // edge of the cubic movable blocks [m]
  double block_mass = 0.5;  // [kg]
  std::vector<Wall> walls;
  std::vector<std::array<double, 2>> blocks;  // block centres in the plane
  std::vector<std::array<double, 2>> starts;  // robot start positions in the plane
};

// A maze map: one character per cell, the first map line is the north (+y)
// edge. '#' wall, '.' or ' ' free, 'R' robot start, 'B' movable block. Lines
// starting with ';' are comments. Cell (row r, column c) of a map with H rows
// has its centre at (c * cell, (H - 1 - r) * cell). Runs of wall cells in a
// row become one box. Throws InputError naming source, line and column.
Layout parse_maze(const std::string& text, const std::string& source, double cell = 1.0);
Layout load_maze(const std::filesystem::path& path, double cell = 1.0);
// maze.txt in the data directory (stsp/core/data.hpp).
std::filesystem::path default_maze_path();

// A rectangle of walls centred on the origin with `robots` starts on a grid
// 1 m apart around the origin (one robot: at the origin) and `blocks`
// movable blocks at positions drawn from `seed`, kept clear of the walls and
// of every start. Throws InputError for a size that leaves no room.
Layout arena_layout(double width, double height, int blocks, std::uint64_t seed,
                    int robots = 1);

// Open ground, or nothing at all (air), with `robots` starts (at least 8)
// 1.5 m apart along x.
Layout open_layout(bool ground, int robots = 8);

}  // namespace stsp::robot
