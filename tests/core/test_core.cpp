// The random module: draws fixed by the toolkit, streams by key.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "stsp/core/random.hpp"

using stsp::Random;

// Literal draws: a change of engine, distribution algorithm, Boost version,
// compiler or platform that alters any of them fails here, before it changes
// a seeded result somewhere else.
TEST(Random, DrawsOfEveryDistributionArePinned) {
  Random bits(1);
  EXPECT_EQ(bits.bits(), 729634373403826472ULL);
  EXPECT_EQ(bits.bits(), 8709537073698009102ULL);
  EXPECT_EQ(bits.bits(), 2702690965930038381ULL);
  Random u(1);
  EXPECT_EQ(u.uniform(), 0.039553558638226419);
  EXPECT_EQ(u.uniform(), 0.47214495083232122);
  EXPECT_EQ(u.uniform(), 0.1465131708409147);
  Random r(1);
  EXPECT_EQ(r.uniform(-2, 3), -1.8022322068088679);
  EXPECT_EQ(r.uniform(-2, 3), 0.36072475416160632);
  EXPECT_EQ(r.uniform(-2, 3), -1.2674341457954266);
  Random g(1);
  EXPECT_EQ(g.normal(), -0.090351167965081233);
  EXPECT_EQ(g.normal(), -1.3036721775640276);
  EXPECT_EQ(g.normal(), 0.24497892292064818);
  EXPECT_EQ(g.normal(), 0.87160179544364846);
  EXPECT_EQ(Random(1, {0}).bits(), 7712288819789024404ULL);
  EXPECT_EQ(Random(1, {1}).bits(), 4998592052616679661ULL);
  EXPECT_EQ(Random(1, {0, 0}).bits(), 15089101197976819701ULL);
  EXPECT_EQ(Random(2).bits(), 2653889735434453647ULL);
  Random k(42, {3, 7});
  EXPECT_EQ(k.normal(), -0.14660792320688862);
  EXPECT_EQ(k.uniform(10, 20), 11.106375288895668);
}

TEST(Random, AStreamRepeatsAndDiffersFromEveryOtherKey) {
  std::set<std::uint64_t> first;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL}) {
    first.insert(Random(seed).bits());
    for (std::uint64_t s = 0; s < 50; ++s) {
      first.insert(Random(seed, {s}).bits());
      first.insert(Random(seed, {7, s}).bits());
      first.insert(Random(seed, {s, 7}).bits());
    }
  }
  // 3 seeds x (1 + 50 + 50 + 50 keys) minus the key {7, 7} counted twice.
  EXPECT_EQ(first.size(), 3u * 150u);
  // A stream does not depend on draws made from another one.
  Random a(5, {1}), b(5, {2}), c(5, {1});
  for (int i = 0; i < 1000; ++i) (void)b.normal();
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.normal(), c.normal());
}

TEST(Random, UniformAndNormalHaveTheirMoments) {
  Random rng(9, {1});
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    lo = std::min(lo, rng.uniform());
    hi = std::max(hi, rng.uniform());
    su += u;
    const double z = rng.normal(1.0, 3.0);
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 3.0, 0.01);
  const double mean = sn / n, var = sn2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.03);  // 4.5 standard errors of the mean
  EXPECT_NEAR(var, 9.0, 0.15);
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(lo, 1e-4);
  EXPECT_LT(hi, 1.0);
  EXPECT_GT(hi, 1.0 - 1e-4);
}

TEST(Random, AnEmptyRangeGivesItsBoundAndAReversedOneIsRefused) {
  Random rng(1);
  EXPECT_EQ(rng.uniform(2.5, 2.5), 2.5);
  EXPECT_THROW(rng.uniform(3, 2), std::invalid_argument);
  EXPECT_THROW(rng.uniform(0, INFINITY), std::invalid_argument);
}

// A saved state continues draw for draw; text that is no state is refused.
TEST(Random, StateRoundTripsAndBadStatesAreRefused) {
  Random a(7, {2});
  for (int i = 0; i < 1000; ++i) a.normal();
  const std::string saved = a.state();
  Random b(99);
  b.set_state(saved);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.normal(), b.normal()) << "draw " << i;
  EXPECT_THROW(b.set_state("1 2 3"), std::invalid_argument);
  EXPECT_THROW(b.set_state(saved + " 5"), std::invalid_argument);
  EXPECT_THROW(b.set_state(""), std::invalid_argument);
}
