#include "stsp/robot/environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "stsp/core/data.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"

namespace stsp::robot {

EnvironmentKind parse_environment(const std::string& name) {
  if (name == "open") return EnvironmentKind::Open;
  if (name == "air") return EnvironmentKind::Air;
  if (name == "arena") return EnvironmentKind::Arena;
  if (name == "maze") return EnvironmentKind::Maze;
  throw InputError(
      fmt::format("environment '{}' is unknown (known: open, air, arena, maze)", name));
}

std::string environment_name(EnvironmentKind k) {
  switch (k) {
    case EnvironmentKind::Open: return "open";
    case EnvironmentKind::Air: return "air";
    case EnvironmentKind::Arena: return "arena";
    case EnvironmentKind::Maze: return "maze";
  }
  return "?";
}

Layout open_layout(bool ground, int robots) {
  if (robots < 1) throw InputError(fmt::format("robot count {} must be >= 1", robots));
  Layout l;
  l.ground = ground;
  // Side by side, 1.5 m apart: three diameters between neighbours.
  for (int i = 0; i < std::max(8, robots); ++i) l.starts.push_back({1.5 * i, 0.0});
  return l;
}

Layout parse_maze(const std::string& text, const std::string& source, double cell) {
  if (!(std::isfinite(cell) && cell > 0))
    throw InputError(fmt::format("maze cell size {} must be > 0 m", cell));
  std::vector<std::pair<int, std::string>> rows;  // (file line, map text)
  std::istringstream in(text);
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == ';') continue;
    rows.emplace_back(lineno, line);
  }
  while (!rows.empty() && rows.back().second.find_first_not_of(' ') == std::string::npos)
    rows.pop_back();
  if (rows.empty()) throw InputError(fmt::format("{}: the maze map has no rows", source));

  // A rectangle of cells with walls all round: a short row or a gap in the
  // edge would be a hole the robot leaves the maze through.
  const std::size_t w = rows.front().second.size();
  for (const auto& [lineno, s] : rows)
    if (s.size() != w)
      throw InputError(fmt::format("{}: line {}: the row has {} cells, the map's first row {}: "
                                   "every row must have the same length",
                                   source, lineno, s.size(), w));
  Layout l;
  const int h = static_cast<int>(rows.size());
  for (int r = 0; r < h; ++r) {
    const auto& [lineno, s] = rows[static_cast<std::size_t>(r)];
    const double y = (h - 1 - r) * cell;
    int run_start = -1;
    auto close_run = [&](int end) {  // wall cells [run_start, end)
      if (run_start < 0) return;
      l.walls.push_back({0.5 * (run_start + end - 1) * cell, y, (end - run_start) * cell, cell});
      run_start = -1;
    };
    for (int c = 0; c < static_cast<int>(s.size()); ++c) {
      const char ch = s[static_cast<std::size_t>(c)];
      const double x = c * cell;
      switch (ch) {
        case '#':
          if (run_start < 0) run_start = c;
          continue;
        case '.': case ' ': break;
        case 'R': l.starts.push_back({x, y}); break;
        case 'B': l.blocks.push_back({x, y}); break;
        default:
          throw InputError(fmt::format(
              "{}: line {}, column {}: unknown map character '{}' (use # wall, . free, "
              "R robot start, B block)",
              source, lineno, c + 1, ch));
      }
      close_run(c);
    }
    close_run(static_cast<int>(s.size()));
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& [lineno, s] = rows[r];
    for (std::size_t c = 0; c < w; ++c) {
      const bool edge = r == 0 || r + 1 == rows.size() || c == 0 || c + 1 == w;
      if (edge && s[c] != '#')
        throw InputError(fmt::format("{}: line {}, column {}: the edge of the map must be wall "
                                     "'#', not '{}'",
                                     source, lineno, c + 1, s[c]));
    }
  }
  if (l.starts.empty())
    throw InputError(fmt::format("{}: the maze map has no robot start 'R'", source));
  return l;
}

Layout load_maze(const std::filesystem::path& path, double cell) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read maze map '{}'", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_maze(ss.str(), path.string(), cell);
}

std::filesystem::path default_maze_path() { return data_file("maze.txt"); }

Layout arena_layout(double width, double height, int blocks, std::uint64_t seed,
                    int robots) {
  Layout l;
  const double t = 0.2;  // wall thickness [m]
  if (!(std::isfinite(width) && std::isfinite(height) && width >= 2.0 && height >= 2.0))
    throw InputError(
        fmt::format("arena {} x {} m is too small: each side must be >= 2 m", width, height));
  if (blocks < 0) throw InputError(fmt::format("block count {} must be >= 0", blocks));
  if (robots < 1) throw InputError(fmt::format("robot count {} must be >= 1", robots));
  const double hx = 0.5 * width, hy = 0.5 * height;
  l.walls = {{0.0, hy + 0.5 * t, width + 2 * t, t},
             {0.0, -hy - 0.5 * t, width + 2 * t, t},
             {hx + 0.5 * t, 0.0, t, height},
             {-hx - 0.5 * t, 0.0, t, height}};
  // Starts on a grid 1 m apart (two diameters), as square as it goes,
  // centred on the origin; each keeps 0.5 m from the walls.
  const double spacing = 1.0;
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots))));
  const int rows = (robots + cols - 1) / cols;
  if (0.5 * (cols - 1) * spacing + 0.5 > hx || 0.5 * (rows - 1) * spacing + 0.5 > hy)
    throw InputError(fmt::format("{} robots do not fit into a {} x {} m arena (a {} x {} grid "
                                 "of starts {} m apart)",
                                 robots, width, height, cols, rows, spacing));
  for (int i = 0; i < robots; ++i)
    l.starts.push_back({(i % cols - 0.5 * (cols - 1)) * spacing,
                        (0.5 * (rows - 1) - i / cols) * spacing});
  // Rejection sampling: blocks clear of the walls, the starts and each other.
  Random rng(seed);
  for (int b = 0, tries = 0; b < blocks; ++tries) {
    if (tries > 10000)
      throw InputError(fmt::format("{} blocks do not fit into a {} x {} m arena", blocks, width,
                                   height));
    const std::array<double, 2> p{rng.uniform(-hx + 0.4, hx - 0.4), rng.uniform(-hy + 0.4, hy - 0.4)};
    bool ok = true;
    for (const auto& q : l.starts) ok = ok && std::hypot(p[0] - q[0], p[1] - q[1]) > 0.8;
    for (const auto& q : l.blocks) ok = ok && std::hypot(p[0] - q[0], p[1] - q[1]) > 0.6;
    if (!ok) continue;
    l.blocks.push_back(p);
    ++b;
  }
  return l;
}

}  // namespace stsp::robot
