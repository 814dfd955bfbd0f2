#include "server/live/half_float.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace psplab::live {
namespace {

TEST(HalfFloat, KnownNumbersHaveTheirIeeeBits) {
  EXPECT_EQ(to_half(0.0), 0x0000);
  EXPECT_EQ(to_half(-0.0), 0x8000);
  EXPECT_EQ(to_half(1.0), 0x3c00);
  EXPECT_EQ(to_half(-2.0), 0xc000);
  EXPECT_EQ(to_half(0.5), 0x3800);
  EXPECT_EQ(to_half(65504.0), 0x7bff);
  EXPECT_EQ(to_half(0x1p-14), 0x0400) << "the smallest normal";
  EXPECT_EQ(to_half(0x1p-24), 0x0001) << "the smallest subnormal";
  EXPECT_EQ(to_half(0x1p-26), 0x0000) << "below half the smallest subnormal: zero";
  EXPECT_EQ(from_half(0x3555), 0x1.554p-2) << "≈ 1/3";
}

TEST(HalfFloat, RoundsToNearestWithTiesToEven) {
  EXPECT_EQ(to_half(1 + 0x1p-11), 0x3c00) << "halfway between 1 and its successor: the even one";
  EXPECT_EQ(to_half(1 + 3 * 0x1p-11), 0x3c02) << "halfway between 1 + 2^-10 and 1 + 2^-9: the even one";
  EXPECT_EQ(to_half(1 + 0x1p-11 + 0x1p-20), 0x3c01) << "past halfway: up";
  EXPECT_EQ(to_half(4095 * 0x1p-12), 0x3c00) << "a tie at the top of a binade rounds up into the next";
  EXPECT_EQ(to_half(1.5 * 0x1p-24), 0x0002) << "a subnormal tie: to even";
}

TEST(HalfFloat, SaturatesInsteadOfOverflowingAndKeepsNan) {
  EXPECT_EQ(to_half(65519.0), 0x7bff);
  EXPECT_EQ(to_half(1e9), 0x7bff);
  EXPECT_EQ(to_half(-1e9), 0xfbff);
  EXPECT_EQ(to_half(std::numeric_limits<double>::infinity()), 0x7bff);
  EXPECT_EQ(to_half(-std::numeric_limits<double>::infinity()), 0xfbff);
  EXPECT_TRUE(std::isnan(from_half(to_half(std::nan("")))));
  EXPECT_TRUE(std::isinf(from_half(0x7c00))) << "an infinite half reads as infinity";
}

TEST(HalfFloat, EveryFiniteHalfSurvivesTheRoundTrip) {
  for (unsigned h = 0; h < 0x10000; ++h) {
    const auto bits = static_cast<std::uint16_t>(h);
    if ((bits & 0x7c00) == 0x7c00) continue;  // infinities and NaNs
    ASSERT_EQ(to_half(from_half(bits)), bits) << std::hex << h;
  }
}

TEST(HalfFloat, TheErrorIsAtMostHalfAQuantum) {
  for (double x = 1e-9; x < kHalfMax; x *= 1.0007) {
    const double back = from_half(to_half(x));
    const double quantum = x < 0x1p-14 ? 0x1p-24 : std::ldexp(1.0, std::ilogb(x) - 10);
    ASSERT_LE(std::fabs(back - x), quantum / 2) << x;
    ASSERT_EQ(from_half(to_half(-x)), -back) << "symmetric at " << x;
  }
}

}  // namespace
}  // namespace psplab::live
