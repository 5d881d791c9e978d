#include "nav/core/pose2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "nav/core/angle.h"

namespace autochair::nav {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Pose2Test, ComposeAppliesRightThenLeft) {
  const Pose2 map_T_odom(1.0, 2.0, kPi / 2);
  const Pose2 odom_T_base(1.0, 0.0, 0.0);
  const Pose2 map_T_base = map_T_odom * odom_T_base;
  EXPECT_NEAR(map_T_base.x(), 1.0, 1e-12);
  EXPECT_NEAR(map_T_base.y(), 3.0, 1e-12);
  EXPECT_NEAR(map_T_base.yaw(), kPi / 2, 1e-12);
}

TEST(Pose2Test, TransformsPoints) {
  const Pose2 p(2.0, 0.0, kPi);
  const Eigen::Vector2d q = p * Eigen::Vector2d(1.0, 0.5);
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), -0.5, 1e-12);
}

TEST(Pose2Test, InverseAndBetweenAreConsistentOnRandomPoses) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a(u(rng), u(rng), u(rng));
    const Pose2 b(u(rng), u(rng), u(rng));
    EXPECT_TRUE(IsNear(a * a.inverse(), Pose2(), 1e-9, 1e-9));
    EXPECT_TRUE(IsNear(a * Pose2::Between(a, b), b, 1e-9, 1e-9));
  }
}

TEST(Pose2Test, YawIsWrapped) {
  EXPECT_NEAR(Pose2(0, 0, 3 * kPi / 2).yaw(), -kPi / 2, 1e-12);
  EXPECT_NEAR(Pose2(0, 0, -kPi).yaw(), kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(7 * kPi), kPi, 1e-9);
}

TEST(Pose2Test, IsNearUsesBothTolerances) {
  EXPECT_TRUE(IsNear(Pose2(0, 0, kPi - 0.01), Pose2(0, 0, -kPi + 0.01), 0.0, 0.03));
  EXPECT_FALSE(IsNear(Pose2(0, 0, 0), Pose2(0.2, 0, 0), 0.1, 1.0));
  EXPECT_FALSE(IsNear(Pose2(0, 0, 0), Pose2(0, 0, 0.2), 1.0, 0.1));
}

}  // namespace
}  // namespace autochair::nav

namespace autochair::nav {
namespace {

TEST(Pose2Test, LiftsToAFloorLevelIsometry) {
  const Pose2 p(1.0, 2.0, std::numbers::pi / 2);
  const Eigen::Vector3d q = ToIsometry3(p) * Eigen::Vector3d(1.0, 0.0, 0.5);
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), 3.0, 1e-12);
  EXPECT_NEAR(q.z(), 0.5, 1e-12);
}

}  // namespace
}  // namespace autochair::nav
