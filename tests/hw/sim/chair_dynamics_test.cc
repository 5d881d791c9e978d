#include "hw/sim/chair_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/core/angle.h"

namespace autochair::hw::sim {
namespace {

FactoryControllerOptions Exact() {
  FactoryControllerOptions o;
  o.latency_min_s = o.latency_max_s = 0.2;
  o.latency_jitter_s = 0.0;
  o.wheel_slip_sigma = 0.0;
  return o;
}

void Advance(ChairDynamics& d, double seconds, double dt = 0.01) {
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) d.Step(dt);
}

TEST(ChairDynamicsTest, CommandsActAfterTheLatency) {
  ChairDynamics d(nav::ChairModel{}, Exact(), 1, nav::Pose2());
  d.SetJoystick({50, 0}, 0.0);
  Advance(d, 0.19);
  EXPECT_EQ(d.linear_speed(), 0.0);
  Advance(d, 0.05);
  EXPECT_GT(d.linear_speed(), 0.0);
}

TEST(ChairDynamicsTest, LatencyIsDrawnPerRunInItsRange) {
  FactoryControllerOptions o;
  double lo = 1, hi = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const double l = ChairDynamics(nav::ChairModel{}, o, seed, nav::Pose2()).latency_s();
    EXPECT_GE(l, 0.1);
    EXPECT_LE(l, 0.4);
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  EXPECT_LT(lo, 0.15);
  EXPECT_GT(hi, 0.35);
}

TEST(ChairDynamicsTest, AccelerationAndSpeedAreLimited) {
  nav::ChairModel chair;
  ChairDynamics d(chair, Exact(), 1, nav::Pose2());
  d.SetJoystick({100, 0}, 0.0);
  Advance(d, 0.2 + 1.0);  // latency, then one second of acceleration
  EXPECT_NEAR(d.linear_speed(), 0.8, 0.02);
  Advance(d, 3.0);
  EXPECT_NEAR(d.linear_speed(), 1.6, 1e-9);
  d.SetJoystick({0, 0}, d.time());
  Advance(d, 0.2 + 1.0);
  EXPECT_NEAR(d.linear_speed(), 0.8, 0.02);
}

TEST(ChairDynamicsTest, TurnDeflectionTurnsInPlace) {
  ChairDynamics d(nav::ChairModel{}, Exact(), 1, nav::Pose2());
  d.SetJoystick({0, 50}, 0.0);
  Advance(d, 3.0);
  EXPECT_NEAR(d.pose().x(), 0.0, 1e-9);
  EXPECT_GT(d.pose().yaw(), 0.5);
  EXPECT_NEAR(d.right_speed(), -d.left_speed(), 1e-9);
}

TEST(ChairDynamicsTest, ReversingSwingsTheCastersWithinTheirLimit) {
  int swung = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    ChairDynamics d(nav::ChairModel{}, Exact(), seed, nav::Pose2());
    d.SetJoystick({30, 0}, 0.0);
    Advance(d, 3.0);
    EXPECT_NEAR(d.pose().yaw(), 0.0, 1e-9) << "forward start with trailing casters: no swing";
    d.SetJoystick({0, 0}, d.time());
    Advance(d, 2.0);
    d.SetJoystick({-30, 0}, d.time());
    Advance(d, 3.0);  // well past 0.3 m of reverse travel
    const double yaw_deg = std::abs(nav::RadToDeg(d.pose().yaw()));
    EXPECT_LE(yaw_deg, 8.0 + 1e-6);
    swung += yaw_deg >= 4.0 - 1e-6;
  }
  EXPECT_EQ(swung, 20);  // every reversal swings by 4..8 degrees
}

TEST(ChairDynamicsTest, EncodersCountWheelRotation) {
  nav::ChairModel chair;
  ChairDynamics d(chair, Exact(), 1, nav::Pose2());
  d.SetJoystick({25, 0}, 0.0);
  Advance(d, 3.0);
  d.SetJoystick({0, 0}, d.time());
  Advance(d, 2.0);
  const double travelled = d.pose().x();
  const WheelTicks t = d.ticks();
  EXPECT_NEAR(t.left * chair.metres_per_tick(), travelled, 2 * chair.metres_per_tick());
  EXPECT_NEAR(t.right * chair.metres_per_tick(), travelled, 2 * chair.metres_per_tick());
}

TEST(ChairDynamicsTest, SlipMakesGroundTravelDifferFromTheEncoders) {
  FactoryControllerOptions o = Exact();
  o.wheel_slip_sigma = 0.05;
  ChairDynamics d(nav::ChairModel{}, o, 3, nav::Pose2());
  d.SetJoystick({40, 0}, 0.0);
  Advance(d, 5.0);
  const double encoder =
      0.5 * (d.ticks().left + d.ticks().right) * nav::ChairModel{}.metres_per_tick();
  EXPECT_GT(std::abs(encoder - d.pose().x()), 1e-3);
  EXPECT_LT(std::abs(encoder - d.pose().x()) / d.pose().x(), 0.1);
}

TEST(ChairDynamicsTest, SameSeedSameTrajectory) {
  auto run = [](std::uint64_t seed) {
    ChairDynamics d(nav::ChairModel{}, FactoryControllerOptions{}, seed, nav::Pose2(1, 2, 0.3));
    for (int i = 0; i < 100; ++i) {
      d.SetJoystick({(i * 37) % 201 - 100, (i * 53) % 201 - 100}, d.time());
      Advance(d, 0.1);
    }
    return d.pose();
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace autochair::hw::sim
