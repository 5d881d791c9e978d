#include "nav/slam/scan_crop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::slam {
namespace {

RangeScan HalfCircle(float range) {
  RangeScan s;
  s.angle_increment = DegToRad(1.0);
  s.angle_min = DegToRad(-89.5);
  s.ranges.assign(180, range);
  s.stamp_s = 4.0;
  return s;
}

TEST(ScanCropTest, KeepsThirtyFiveDegreesEitherSide) {
  const RangeScan out = CropScan(HalfCircle(3.0f), {});
  // Beam centres -34.5 .. 34.5 deg: 70 beams.
  ASSERT_EQ(out.ranges.size(), 70u);
  EXPECT_NEAR(RadToDeg(out.angle_min), -34.5, 1e-9);
  EXPECT_NEAR(out.angle_increment, DegToRad(1.0), 1e-12);
  EXPECT_EQ(out.stamp_s, 4.0);
  for (float r : out.ranges) EXPECT_EQ(r, 3.0f);
}

TEST(ScanCropTest, FartherThanTheCameraReachesIsNoReturn) {
  RangeScan in = HalfCircle(4.0f);
  in.ranges[90] = 4.6f;  // +0.5 deg, in view but too far
  in.ranges[91] = 4.5f;  // exactly at the limit: kept
  const RangeScan out = CropScan(in, {});
  const std::size_t i = static_cast<std::size_t>(
      std::lround((in.angle_min + 90 * in.angle_increment - out.angle_min) / out.angle_increment));
  EXPECT_TRUE(std::isinf(out.ranges[i]));
  EXPECT_EQ(out.ranges[i + 1], 4.5f);
  EXPECT_EQ(out.ranges[i - 1], 4.0f);
}

TEST(ScanCropTest, ABeamOnTheEdgeIsKept) {
  RangeScan s;
  s.angle_min = DegToRad(-40);
  s.angle_increment = DegToRad(5);
  s.ranges.assign(17, 1.0f);  // -40 .. 40 deg
  const RangeScan out = CropScan(s, {});
  EXPECT_EQ(out.ranges.size(), 15u);  // -35 .. 35 deg
  EXPECT_NEAR(RadToDeg(out.angle_min), -35, 1e-9);
}

TEST(ScanCropTest, OptionsAreValidated) {
  EXPECT_TRUE(ScanCropOptions{}.Validate().ok());
  ScanCropOptions bad;
  bad.max_range_m = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace autochair::nav::slam
