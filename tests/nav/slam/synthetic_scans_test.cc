#include "tests/nav/slam/synthetic_scans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace autochair::nav::slam::testing {
namespace {

TEST(SyntheticScansTest, RangesInTheRoomAreExact) {
  const SegmentWorld room = AnalyticRoom();
  // From (4, 3) facing +x: the beam nearest straight ahead hits the right wall at x = 8.
  const RangeScan scan = SimulateScan(room, Pose2(4, 3, 0), 180);
  const double a = scan.angle_min + 90 * scan.angle_increment;  // +0.5 deg
  EXPECT_NEAR(scan.ranges[90], 4.0 / std::cos(a), 1e-5);
  // Facing +y, straight ahead is the top wall at y = 6 (3 m).
  const RangeScan up = SimulateScan(room, Pose2(4, 3, std::numbers::pi / 2), 180);
  EXPECT_NEAR(up.ranges[90], 3.0 / std::cos(a), 1e-5);
}

TEST(SyntheticScansTest, BeyondMaxRangeIsNoReturn) {
  const RangeScan scan = SimulateScan(AnalyticRoom(), Pose2(4, 3, 0), 180, std::numbers::pi, 2.0);
  EXPECT_TRUE(std::isinf(scan.ranges[90]));
}

TEST(SyntheticScansTest, TheCorridorTourStaysInTheCorridor) {
  const auto tour = CorridorTour(12, 2, 0.3, 1);
  ASSERT_GT(tour.size(), 100u);
  const SegmentWorld world = SquareCorridor(12, 2);
  for (const Pose2& p : tour) {
    const RangeScan s = SimulateScan(world, p, 36, 2 * std::numbers::pi, 30);
    for (float r : s.ranges) EXPECT_LT(r, 12.0f);  // enclosed: every beam hits a wall
  }
}

}  // namespace
}  // namespace autochair::nav::slam::testing
