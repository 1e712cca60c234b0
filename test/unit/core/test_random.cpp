#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/random.h"

using uav_mdp_nav::core::RandomSource;
using uav_mdp_nav::core::Xoshiro256Plus;

TEST(Random, SameSeedSameSequenceDifferentSeedDifferent)
{
  Xoshiro256Plus a(42), b(42), c(43);
  int differences = 0;
  for (int i = 0; i < 1000; ++i)
  {
    const auto va = a();
    EXPECT_EQ(va, b());
    differences += va != c() ? 1 : 0;
  }
  EXPECT_GT(differences, 990);
}

TEST(Random, StandardNormalHasUnitMoments)
{
  RandomSource rng(7);
  const int n = 400000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double z = rng.standardNormal();
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  const double mean = sum / n;
  const double variance = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));              // 5 sigma
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / n));    // var of sample variance = 2/n
  EXPECT_NEAR(sum_4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));  // kurtosis of a normal; var(z^4) = 96
}

TEST(Random, Uniform01StaysInRange)
{
  RandomSource rng(3);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i)
  {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

TEST(Random, StreamSeedsAreDistinct)
{
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 1000; ++i)
  {
    seeds.push_back(RandomSource::streamSeed(5, i));
  }
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::unique(seeds.begin(), seeds.end()), seeds.end());
}
