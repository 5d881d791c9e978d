#include "nav/planning/local_path.h"

#include <gtest/gtest.h>

#include <numbers>

namespace autochair::nav::planning {
namespace {

TEST(LocalPathTest, ArcLengthNearestAndPointsAhead) {
  const LocalPath path({Pose2(0, 0, 0), Pose2(2, 0, 0), Pose2(2, 2, 0)});
  EXPECT_DOUBLE_EQ(path.length(), 4.0);
  const PathPoint p = path.Nearest({1.0, 0.3}, 0, 4);
  EXPECT_NEAR(p.s, 1.0, 1e-12);
  EXPECT_NEAR(p.distance, 0.3, 1e-12);
  EXPECT_NEAR(p.yaw, 0.0, 1e-12);
  const PathPoint a = path.At(3.0);
  EXPECT_TRUE(a.point.isApprox(Eigen::Vector2d(2, 1)));
  EXPECT_NEAR(a.yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_TRUE(path.At(10).point.isApprox(Eigen::Vector2d(2, 2)));
}

TEST(LocalPathTest, TheWindowKeepsAPathThatPassesNearItselfInOrder) {
  // A U: out along y = 0, back along y = 0.4.
  const LocalPath path({Pose2(0, 0, 0), Pose2(3, 0, 0), Pose2(3, 0.4, 0), Pose2(0, 0.4, 0)});
  const Eigen::Vector2d between(1.0, 0.25);  // nearer the way back
  EXPECT_NEAR(path.Nearest(between, 0, path.length()).s, 3.4 + 2.0, 1e-9);
  EXPECT_NEAR(path.Nearest(between, 0.5, 2.5).s, 1.0, 1e-9);
}

TEST(LocalPathTest, RepeatedPointsAndSinglePoints) {
  const LocalPath twice({Pose2(0, 0, 0), Pose2(0, 0, 0), Pose2(0, 1, 0)});
  EXPECT_NEAR(twice.Nearest({0.1, 0}, 0, 1).yaw, std::numbers::pi / 2, 1e-12);
  const LocalPath one({Pose2(1, 1, 0.5)});
  EXPECT_DOUBLE_EQ(one.length(), 0.0);
  EXPECT_NEAR(one.Nearest({1, 2}, 0, 0).distance, 1.0, 1e-12);
  EXPECT_NEAR(one.At(0).yaw, 0.5, 1e-12);
}

}  // namespace
}  // namespace autochair::nav::planning
