#include "stsp/core/random.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/seed_seq.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace stsp {

struct Random::Engine {
  boost::random::mt19937_64 gen;
};

Random::Random(std::uint64_t seed, std::initializer_list<std::uint64_t> stream)
    : engine_(std::make_unique<Engine>()) {
  // 32-bit words, low half first: the seed, then the key. The key's length is
  // part of the sequence, so {} and {0} are different streams.
  std::vector<std::uint32_t> words;
  auto push = [&](std::uint64_t v) {
    words.push_back(static_cast<std::uint32_t>(v));
    words.push_back(static_cast<std::uint32_t>(v >> 32));
  };
  push(seed);
  for (std::uint64_t k : stream) push(k);
  boost::random::seed_seq seq(words.begin(), words.end());
  engine_->gen.seed(seq);
}

Random::~Random() = default;
Random::Random(Random&&) noexcept = default;
Random& Random::operator=(Random&&) noexcept = default;

std::uint64_t Random::bits() { return engine_->gen(); }

double Random::uniform() { return boost::random::uniform_01<double>()(engine_->gen); }

double Random::uniform(double lo, double hi) {
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument(fmt::format("uniform range [{}, {}) is not a finite interval", lo, hi));
  // Boost's draw loops until it is below hi, which never happens for an empty range.
  if (lo == hi) return lo;
  return boost::random::uniform_real_distribution<double>(lo, hi)(engine_->gen);
}

double Random::normal() { return boost::random::normal_distribution<double>(0.0, 1.0)(engine_->gen); }

double Random::normal(double mean, double sigma) { return mean + sigma * normal(); }

std::string Random::state() const {
  std::ostringstream os;
  os << engine_->gen;
  return os.str();
}

void Random::set_state(const std::string& text) {
  std::istringstream is(text);
  boost::random::mt19937_64 gen;
  is >> gen;
  // Boost's reader sets failbit when the last word ends the text, so the
  // check is that the state read writes back as the text given.
  std::ostringstream back;
  back << gen;
  const auto end = text.find_last_not_of(" \t\r\n");
  if (is.bad() || back.str() != text.substr(0, end == std::string::npos ? 0 : end + 1))
    throw std::invalid_argument(
        fmt::format("random generator state '{:.40}' is not a state of {}", text, generator_name()));
  engine_->gen = gen;
}

std::string Random::generator_name() {
  return "mt19937_64+boost::random (uniform_real, ziggurat normal)";
}

}  // namespace stsp
