#pragma once
// Seeded random numbers whose values are defined by the toolkit, not by the
// C++ standard library: the engine is the 64-bit Mersenne Twister
// (mt19937_64, fixed by its published recurrence) and the distributions are
// Boost.Random's (uniform: an integer draw scaled to the range; normal: the
// ziggurat), whose algorithms are part of their source, where
// std::uniform_real_distribution and std::normal_distribution are each
// library's own. A seed therefore gives the same draws with any compiler and
// standard library on IEEE-754 hardware (the distributions are compiled
// without floating-point contraction; the normal's rare wedge test calls
// exp(), which glibc rounds correctly). tests/core pins draws to literals, so
// a change of Boost or platform that altered them would fail.
//
// Streams: Random(seed, {k1, k2, ...}) is the stream with key (k1, k2, ...)
// of `seed`. The key and the seed fill the engine's whole state through the
// seed sequence of [rand.util.seedseq], so different keys give unrelated
// sequences and a stream does not depend on how many draws another one made.
// Name the user of the draws in the key rather than offsetting the seed
// (seed + i collides with seed' + i' whenever the sums agree):
//   Random noise(seed, {robot_index});
//   Random kick(seed, {kKickStream, grid_index});
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>

namespace stsp {

class Random {
 public:
  explicit Random(std::uint64_t seed, std::initializer_list<std::uint64_t> stream = {});
  ~Random();
  Random(Random&&) noexcept;
  Random& operator=(Random&&) noexcept;
  Random(const Random&) = delete;
  Random& operator=(const Random&) = delete;

  std::uint64_t bits();                  // 64 uniformly distributed bits
  double uniform();                      // in [0, 1)
  double uniform(double lo, double hi);  // in [lo, hi); lo when lo == hi
  double normal();                       // standard normal
  double normal(double mean, double sigma);

  // The whole state as text (the distributions keep none of their own), to
  // save a run and continue it draw for draw; set_state throws
  // std::invalid_argument naming what it got when the text is not a state.
  std::string state() const;
  void set_state(const std::string& text);
  // Engine and distributions, as stored next to a saved state.
  static std::string generator_name();

 private:
  struct Engine;
  std::unique_ptr<Engine> engine_;
};

}  // namespace stsp
