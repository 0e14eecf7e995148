// Joint angle <-> encoder count conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "arcsym/hal/joint_encoder.hpp"

namespace hal = arcsym::hal;

TEST(JointEncoder, HandComputedValues) {
  hal::JointEncoder e;  // 16384 counts per motor revolution, gear 1
  EXPECT_EQ(hal::joint_to_counts(e, std::numbers::pi / 2).counts, 4096);
  e.gear_ratio = 2.0;
  e.offset_counts = 100;
  e.direction = -1;
  // pi/2 joint = 1/4 joint rev = 1/2 motor rev = 8192 counts, reversed, plus offset.
  EXPECT_EQ(hal::joint_to_counts(e, std::numbers::pi / 2).counts, 100 - 8192);
  EXPECT_DOUBLE_EQ(hal::counts_to_joint(e, 100 - 8192), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(hal::counts_to_joint(e, 100), 0.0);
}

TEST(JointEncoder, PumaDefaults) {
  const auto enc = hal::puma560_encoders();
  // Joint 1: 62.61 motor turns per joint turn, 16384 counts per motor turn.
  EXPECT_NEAR(hal::counts_per_radian(enc[0]), 16384.0 * 62.61 / (2 * std::numbers::pi), 1e-9);
  EXPECT_EQ(hal::joint_to_counts(enc[0], 2 * std::numbers::pi).counts, 1025802);  // 1025802.24
  EXPECT_EQ(enc[2].direction, -1);
  for (const auto& e : enc) EXPECT_TRUE(hal::valid(e));
}

TEST(JointEncoder, CountsRoundTripExactly) {
  for (const auto& e : hal::puma560_encoders()) {
    for (std::int32_t c : {-2'000'000'000, -1'000'001, -1, 0, 1, 12345, 999'999, 2'000'000'000}) {
      EXPECT_EQ(hal::joint_to_counts(e, hal::counts_to_joint(e, c)).counts, c);
    }
  }
}

TEST(JointEncoder, RadiansRoundTripWithinHalfACount) {
  const auto enc = hal::puma560_encoders();
  for (std::size_t j = 0; j < enc.size(); ++j) {
    const double half = 0.5 / hal::counts_per_radian(enc[j]);
    for (int k = -100; k <= 100; ++k) {
      const double theta = 0.0314159 * k + 0.001 * static_cast<double>(j);
      const auto c = hal::joint_to_counts(enc[j], theta);
      ASSERT_TRUE(c.in_range);
      EXPECT_LE(std::fabs(hal::counts_to_joint(enc[j], c.counts) - theta), half * (1 + 1e-12));
    }
  }
}

TEST(JointEncoder, RejectsUnrepresentableAngles) {
  const auto e = hal::puma560_encoders()[1];
  const auto big = hal::joint_to_counts(e, 1e6);
  EXPECT_FALSE(big.in_range);
  EXPECT_EQ(big.counts, INT32_MAX);
  EXPECT_FALSE(hal::joint_to_counts(e, -1e6).in_range);
  EXPECT_FALSE(hal::joint_to_counts(e, std::nan("")).in_range);
  hal::JointEncoder bad;
  bad.direction = 0;
  EXPECT_FALSE(hal::valid(bad));
}
