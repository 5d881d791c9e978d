#include "hw/driver/wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hw/sim/chair_dynamics.h"

namespace autochair::hw {
namespace {

WheelTicks Ticks(double t, std::int64_t l, std::int64_t r) {
  return {nav::TimeFromSeconds(t), l, r};
}

TEST(WheelOdometryTest, StraightAndInPlaceMotion) {
  nav::ChairModel chair;
  WheelOdometry odo(chair);
  const auto per_metre = static_cast<std::int64_t>(std::lround(1.0 / chair.metres_per_tick()));
  ASSERT_TRUE(odo.Update(Ticks(0, 0, 0)));
  ASSERT_TRUE(odo.Update(Ticks(1, per_metre, per_metre)));
  EXPECT_NEAR(odo.odometry().value.odom_T_base.x(), 1.0, 1e-3);
  EXPECT_NEAR(odo.odometry().value.velocity.linear, 1.0, 1e-3);
  // Opposite wheels by a quarter of the turning circle: 90 degrees left.
  const auto quarter = static_cast<std::int64_t>(
      std::lround(std::numbers::pi / 2 * chair.wheel_separation / 2 / chair.metres_per_tick()));
  ASSERT_TRUE(odo.Update(Ticks(3, per_metre - quarter, per_metre + quarter)));
  EXPECT_NEAR(odo.odometry().value.odom_T_base.yaw(), std::numbers::pi / 2, 1e-3);
  EXPECT_NEAR(odo.odometry().value.odom_T_base.x(), 1.0, 1e-3);
}

TEST(WheelOdometryTest, ImpossibleJumpsAndOldSamplesAreRejected) {
  WheelOdometry odo(nav::ChairModel{});
  ASSERT_TRUE(odo.Update(Ticks(0, 0, 0)));
  EXPECT_FALSE(odo.Update(Ticks(0.1, 100000, 0)));  // ~26 m in 0.1 s
  EXPECT_FALSE(odo.Update(Ticks(-1, 0, 0)));
  EXPECT_EQ(odo.rejected_samples(), 2);
  EXPECT_EQ(odo.odometry().value.odom_T_base, nav::Pose2());
}

TEST(WheelOdometryTest, CountsThatJumpedAndCountOnAreMeasuredFromTheJump) {
  nav::ChairModel chair;
  WheelOdometry odo(chair);
  const auto cm = static_cast<std::int64_t>(std::lround(0.01 / chair.metres_per_tick()));
  ASSERT_TRUE(odo.Update(Ticks(0.0, 0, 0)));
  EXPECT_FALSE(odo.Update(Ticks(0.1, 500000, 500000)));  // the counter jumped
  EXPECT_EQ(odo.jumps(), 1);
  // Counting on from there is motion again, not the same jump every time.
  EXPECT_TRUE(odo.Update(Ticks(0.2, 500000 + cm, 500000 + cm)));
  EXPECT_TRUE(odo.Update(Ticks(0.3, 500000 + 2 * cm, 500000 + 2 * cm)));
  EXPECT_EQ(odo.jumps(), 1);
  EXPECT_NEAR(odo.odometry().value.odom_T_base.x(), 0.02, 1e-3);
  EXPECT_NEAR(odo.odometry().value.velocity.linear, 0.1, 1e-2);
}

// Drives a 2 m square (forward, turn in place) through the simulated chair with its latency,
// slip and caster swing, and compares dead reckoning with the truth.
TEST(WheelOdometryTest, SquarePathAgainstGroundTruth) {
  nav::ChairModel chair;
  sim::ChairDynamics plant(chair, sim::FactoryControllerOptions{}, 11, nav::Pose2());
  WheelOdometry odo(chair);
  odo.Update(plant.ticks());
  auto drive = [&](JoystickCommand c, double seconds) {
    plant.SetJoystick(c, plant.time());
    for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
      plant.Step(0.01);
      if (i % 10 == 9) ASSERT_TRUE(odo.Update(plant.ticks()));
    }
  };
  double path = 0;
  for (int side = 0; side < 4; ++side) {
    const double before = odo.odometry().value.distance_m;
    drive({30, 0}, 4.0);
    drive({0, 0}, 1.5);
    path += odo.odometry().value.distance_m - before;
    drive({0, 40}, 2.0);
    drive({0, 0}, 1.5);
  }
  const nav::Pose2 est = odo.odometry().value.odom_T_base;
  const nav::Pose2 truth = plant.pose();
  const double error = std::hypot(est.x() - truth.x(), est.y() - truth.y());
  // Slip (1%) and caster swing (up to 8 degrees per start) make dead reckoning drift a little;
  // it must stay a small fraction of the path.
  EXPECT_GT(path, 6.0);
  EXPECT_LT(error, 0.08 * path) << "estimate " << est << " truth " << truth;
  EXPECT_LT(std::abs(std::remainder(est.yaw() - truth.yaw(), 2 * std::numbers::pi)), 0.6);
}

}  // namespace
}  // namespace autochair::hw
