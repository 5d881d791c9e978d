#include "nav/core/twist_motion.h"

#include <gtest/gtest.h>

#include <numbers>

namespace autochair::nav {
namespace {

TEST(TwistMotionTest, StraightLineArcAndTurnOnTheSpot) {
  EXPECT_TRUE(IsNear(IntegrateTwist({0.5, 0.0}, 2.0), Pose2(1.0, 0.0, 0.0), 1e-12, 1e-12));
  // A quarter circle of radius 1 m to the left.
  const Pose2 arc = IntegrateTwist({std::numbers::pi / 2, std::numbers::pi / 2}, 1.0);
  EXPECT_TRUE(IsNear(arc, Pose2(1.0, 1.0, std::numbers::pi / 2), 1e-9, 1e-9));
  EXPECT_TRUE(IsNear(IntegrateTwist({0.0, -1.0}, 0.5), Pose2(0.0, 0.0, -0.5), 1e-12, 1e-12));
}

}  // namespace
}  // namespace autochair::nav
