#include "hw/driver/wheelchair_driver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hw/driver/wheel_odometry.h"
#include "hw/sim/chair_dynamics.h"

namespace autochair::hw {
namespace {

using nav::FromSeconds;
using nav::TimeFromSeconds;

// The driver closing the loop over the simulated chair at 10 Hz.
struct Loop {
  explicit Loop(std::uint64_t seed, double latency)
      : plant(chair, Options(latency), seed, nav::Pose2()), odo(chair), driver(chair, {}) {
    odo.Update(plant.ticks());
  }
  static sim::FactoryControllerOptions Options(double latency) {
    sim::FactoryControllerOptions o;
    o.latency_min_s = o.latency_max_s = latency;
    return o;
  }
  // Runs `seconds` with the command re-sent every tick; returns measured speeds per tick.
  std::vector<double> Run(nav::Twist command, double seconds) {
    std::vector<double> speeds;
    for (int k = 0; k < static_cast<int>(std::lround(seconds * 10)); ++k) {
      const nav::Time now = TimeFromSeconds(plant.time());
      odo.Update(plant.ticks());
      const auto out = driver.Update(nav::Stamped<nav::Twist>{now, command}, odo.left_speed(),
                                     odo.right_speed(), now);
      plant.SetJoystick(out, plant.time());
      for (int i = 0; i < 10; ++i) plant.Step(0.01);
      speeds.push_back(plant.linear_speed());
    }
    return speeds;
  }
  nav::ChairModel chair;
  sim::ChairDynamics plant;
  WheelOdometry odo;
  WheelchairDriver driver;
};

TEST(WheelchairDriverTest, TracksASpeedStepWithinTheLatency) {
  for (double latency : {0.1, 0.25, 0.4}) {
    Loop loop(5, latency);
    const auto speeds = loop.Run({0.5, 0.0}, 6.0);
    // Latency + ramp at 0.8 m/s^2 (0.625 s) + one tick of sampling: then within 5%.
    const int settled = static_cast<int>(std::ceil((latency + 0.625 + 0.3) * 10));
    double peak = 0;
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      peak = std::max(peak, speeds[k]);
      if (static_cast<int>(k) >= settled) {
        EXPECT_NEAR(speeds[k], 0.5, 0.025) << "latency " << latency << " tick " << k;
      }
    }
    EXPECT_LT(peak, 0.55) << "overshoot at latency " << latency;
  }
}

TEST(WheelchairDriverTest, CorrectsSlipBiasWithTheIntegralTerm) {
  nav::ChairModel chair;
  WheelchairDriver driver(chair, {});
  // Wheels measured 10% slow for a while: the output must rise above feed-forward.
  JoystickCommand out;
  for (int k = 0; k < 50; ++k) {
    const nav::Time now = TimeFromSeconds(k * 0.1);
    out = driver.Update(nav::Stamped<nav::Twist>{now, {0.8, 0}}, 0.72, 0.72, now);
  }
  EXPECT_GT(out.forward, 50);  // feed-forward alone is 0.8 / 1.6 = 50%
  EXPECT_LE(out.forward, 70);
}

TEST(WheelchairDriverTest, ZeroesWhenCommandsStop) {
  WheelchairDriver driver(nav::ChairModel{}, {});
  const nav::Stamped<nav::Twist> cmd{TimeFromSeconds(10.0), {0.8, 0.2}};
  EXPECT_NE(driver.Update(cmd, 0, 0, TimeFromSeconds(10.0)), (JoystickCommand{}));
  EXPECT_NE(driver.Update(cmd, 0, 0, TimeFromSeconds(10.29)), (JoystickCommand{}));
  EXPECT_EQ(driver.Update(cmd, 0, 0, TimeFromSeconds(10.31)), (JoystickCommand{}));
  EXPECT_TRUE(driver.timed_out());
  EXPECT_EQ(driver.Update(std::nullopt, 0, 0, TimeFromSeconds(11)), (JoystickCommand{}));
  // A command from the future (clock trouble) is not trusted either.
  EXPECT_EQ(driver.Update(nav::Stamped<nav::Twist>{TimeFromSeconds(20), {0.5, 0}}, 0, 0,
                          TimeFromSeconds(11)),
            (JoystickCommand{}));
}

TEST(WheelchairDriverTest, DeflectionsSaturate) {
  WheelchairDriver driver(nav::ChairModel{}, {});
  const nav::Time now = TimeFromSeconds(1);
  const auto out = driver.Update(nav::Stamped<nav::Twist>{now, {5.0, -9.0}}, 0, 0, now);
  EXPECT_EQ(out.forward, 100);
  EXPECT_EQ(out.turn, -100);
}

}  // namespace
}  // namespace autochair::hw
