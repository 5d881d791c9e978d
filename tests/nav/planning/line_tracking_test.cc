#include "nav/planning/line_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nav/core/twist.h"
#include "nav/core/twist_motion.h"

namespace autochair::nav::planning {
namespace {

TEST(LineTrackingTest, ErrorIsLeftPositiveAndHeadingRelativeToTheLine) {
  // The line runs north (+y) through (1, 0).
  const double north = std::numbers::pi / 2;
  const LineError left = ErrorToLine(Pose2(0.8, 3.0, north + 0.1), {1.0, 0.0}, north);
  EXPECT_NEAR(left.lateral_m, 0.2, 1e-12);  // x < 1 is the line's left when going north
  EXPECT_NEAR(left.heading, 0.1, 1e-12);
  const LineError right = ErrorToLine(Pose2(1.05, -2.0, north - 0.2), {1.0, 0.0}, north);
  EXPECT_NEAR(right.lateral_m, -0.05, 1e-12);
  EXPECT_NEAR(right.heading, -0.2, 1e-12);
}

TEST(LineTrackingTest, TurnsTowardsTheLine) {
  const double d = 0.3;
  // Left of the line and parallel: turn right (negative yaw rate); right of it: turn left.
  EXPECT_LT(LineTrackingYawRate({0.05, 0.0}, 0.4, d, 0.0), 0.0);
  EXPECT_GT(LineTrackingYawRate({-0.05, 0.0}, 0.4, d, 0.0), 0.0);
  // On the line but pointing left of it: turn right, even standing still with heading gain.
  EXPECT_LT(LineTrackingYawRate({0.0, 0.05}, 0.4, d, 0.0), 0.0);
  EXPECT_LT(LineTrackingYawRate({0.0, 0.05}, 0.0, d, 2.0), 0.0);
  EXPECT_EQ(LineTrackingYawRate({0.0, 0.05}, 0.0, d, 0.0), 0.0);
}

// A kinematic chair at constant speed under the law, every 10 ms: the error dies out within
// a few distance constants without swinging through the line.
TEST(LineTrackingTest, SettlesOntoTheLineWithinAFewDistanceConstants) {
  for (const double speed : {0.12, 0.4, 1.0}) {
    for (const auto& [y0, yaw0] :
         {std::pair{0.10, 0.0}, {-0.10, 0.0}, {0.0, 0.09}, {0.05, -0.05}}) {
      Pose2 pose(0.0, y0, yaw0);  // the line is the x axis
      double overshoot = 0.0;
      const double d = 0.3;
      for (double x = 0; pose.x() < 4 * d;) {
        const LineError e = ErrorToLine(pose, {0.0, 0.0}, 0.0);
        if (y0 != 0) overshoot = std::max(overshoot, -std::copysign(1.0, y0) * e.lateral_m);
        const double w = LineTrackingYawRate(e, speed, d, 0.0);
        pose = pose * IntegrateTwist(Twist{speed, w}, 0.01);
        x = pose.x();
      }
      const LineError end = ErrorToLine(pose, {0.0, 0.0}, 0.0);
      EXPECT_LT(std::abs(end.lateral_m), 0.01) << "speed " << speed << " y0 " << y0;
      EXPECT_LT(std::abs(end.heading), 0.03) << "speed " << speed << " yaw0 " << yaw0;
      EXPECT_LT(overshoot, 0.005) << "speed " << speed << " y0 " << y0;
    }
  }
}

}  // namespace
}  // namespace autochair::nav::planning
