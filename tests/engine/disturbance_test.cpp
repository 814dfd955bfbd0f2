#include "engine/disturbance.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

namespace psplab {
namespace {

TEST(Disturbance, ProfilesFollowTheirDefinitions) {
  Disturbance d;
  d.start = 1.0;
  d.duration = 0.05;
  EXPECT_EQ(d.factor(0.99), 0.0);
  EXPECT_EQ(d.factor(1.0), 1.0);
  EXPECT_EQ(d.factor(1.049), 1.0);
  EXPECT_EQ(d.factor(1.05), 0.0);
  d.profile = DisturbanceProfile::sine;
  d.duration = 10;
  d.frequency = 2.0;
  EXPECT_NEAR(d.factor(1.125), 1.0, 1e-12);
  EXPECT_NEAR(d.factor(1.375), -1.0, 1e-12);
}

TEST(Disturbance, GaussianNoiseIsSeededAndStandard) {
  GaussianNoise a(7), b(7), c(8);
  double sum = 0, sum_sq = 0;
  bool differs = false;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    differs = differs || x != c.next();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 1.0, 0.01);
}

TEST(Disturbance, GaussianNoiseContinuesFromItsStateEvenBetweenAPairsSamples) {
  GaussianNoise original(7);
  for (int k = 0; k < 3; ++k) original.next();  // odd: the pair's second sample waits
  ASSERT_TRUE(original.state().has_spare);
  GaussianNoise resumed(original.state());
  for (int k = 0; k < 10; ++k)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(original.next()), std::bit_cast<std::uint64_t>(resumed.next()));
  EXPECT_EQ(original.state().counter, resumed.state().counter);
}

}  // namespace
}  // namespace psplab
