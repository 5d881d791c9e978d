#include "nav/executive/safety_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace autochair::nav::executive {
namespace {

using costmap::Costmap;
using costmap::Footprint;
using costmap::kFreeCost;
using costmap::kLethalCost;

const Footprint kChair = Footprint::FromChair(ChairModel{});  // front 0.535, half width 0.33

// A 6 m x 6 m free map at 5 cm centred on the origin.
Costmap FreeMap() { return Costmap({-3.0, -3.0}, 0.05, 120, 120, kFreeCost); }

// Marks the cells along the segment a-b lethal.
void Wall(Costmap& map, Eigen::Vector2d a, Eigen::Vector2d b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (map.resolution() / 4))) + 1;
  for (int i = 0; i <= n; ++i) {
    if (auto c = map.WorldToCell(a + (b - a) * i / n)) map.at(*c) = kLethalCost;
  }
}
// A wall across the chair's way, `gap` m ahead of the front edge (negative: behind the back).
void WallAcross(Costmap& map, double gap) {
  const double x = gap >= 0 ? kChair.front + gap : kChair.back + gap;
  Wall(map, {x, -1.5}, {x, 1.5});
}
// A wall along the chair's left side, `gap` m from it.
void WallLeft(Costmap& map, double gap) {
  Wall(map, {-2.0, kChair.half_width + gap}, {2.0, kChair.half_width + gap});
}

class SafetyGateTest : public ::testing::Test {
 protected:
  // Every input fresh (50 ms old), the chair at the origin facing +x, a free map.
  SafetyInput Input(double v, double w) {
    SafetyInput in;
    in.command = Twist{v, w};
    in.now = TimeFromSeconds(100.0);
    in.camera_stamp = in.odometry_stamp = in.localization_stamp = TimeFromSeconds(99.95);
    in.local_costmap = &map_;
    in.footprint = kChair;
    return in;
  }
  SafetyVerdict Check(const SafetyInput& in) { return Gate(in, options_); }

  Costmap map_ = FreeMap();
  SafetyGateOptions options_;
};

TEST_F(SafetyGateTest, PassesAFreeCommandUnchanged) {
  const SafetyVerdict v = Check(Input(0.8, 0.2));
  EXPECT_EQ(v.reason, SafetyReason::kOk);
  EXPECT_EQ(v.code(), "ok");
  EXPECT_EQ(v.command, (Twist{0.8, 0.2}));
  EXPECT_TRUE(v.message.empty());
  EXPECT_FALSE(v.stopped());
}

TEST_F(SafetyGateTest, EstopStops) {
  SafetyInput in = Input(0.5, 0.0);
  in.estop_latched = true;
  const SafetyVerdict v = Check(in);
  EXPECT_EQ(v.code(), "estop");
  EXPECT_TRUE(v.command.IsZero());
  EXPECT_TRUE(v.stopped());
  EXPECT_FALSE(v.message.empty());
}

TEST_F(SafetyGateTest, EachStaleInputStopsWithItsReason) {
  struct Case {
    std::optional<Time> SafetyInput::*stamp;
    double limit;
    const char* code;
  };
  for (const Case& c : {Case{&SafetyInput::camera_stamp, 0.3, "stale_camera"},
                        Case{&SafetyInput::odometry_stamp, 0.2, "stale_odometry"},
                        Case{&SafetyInput::localization_stamp, 1.0, "stale_localization"}}) {
    SafetyInput in = Input(0.5, 0.0);
    in.*c.stamp = in.now - FromSeconds(c.limit - 0.01);
    EXPECT_EQ(Check(in).reason, SafetyReason::kOk) << c.code;
    in.*c.stamp = in.now - FromSeconds(c.limit + 0.01);
    const SafetyVerdict v = Check(in);
    EXPECT_EQ(v.code(), c.code);
    EXPECT_TRUE(v.command.IsZero());
    EXPECT_NE(v.message.find("late"), std::string::npos) << v.message;
  }
}

TEST_F(SafetyGateTest, AnInputGoingStaleStopsInTheSameCall) {
  SafetyInput in = Input(0.5, 0.0);
  in.camera_stamp = in.now;
  EXPECT_EQ(Check(in).reason, SafetyReason::kOk);
  // The next tick brings no new frame: the same stamp is now 0.31 s old.
  in.now += FromSeconds(0.31);
  in.odometry_stamp = in.localization_stamp = in.now;
  EXPECT_EQ(Check(in).code(), "stale_camera");
}

TEST_F(SafetyGateTest, NeverReceivedInputsStop) {
  SafetyInput in = Input(0.5, 0.0);
  in.localization_stamp.reset();
  SafetyVerdict v = Check(in);
  EXPECT_EQ(v.code(), "stale_localization");
  EXPECT_NE(v.message.find("no position"), std::string::npos) << v.message;
  in = Input(0.5, 0.0);
  in.camera_stamp.reset();
  EXPECT_EQ(Check(in).code(), "stale_camera");
  in = Input(0.5, 0.0);
  in.odometry_stamp.reset();
  EXPECT_EQ(Check(in).code(), "stale_odometry");
}

TEST_F(SafetyGateTest, StampsFromTheFutureAreAFault) {
  SafetyInput in = Input(0.5, 0.0);
  in.odometry_stamp = in.now + FromSeconds(1.0);
  EXPECT_EQ(Check(in).code(), "stale_odometry");
}

TEST_F(SafetyGateTest, NoCostmapOrInvalidInputStops) {
  SafetyInput in = Input(0.5, 0.0);
  in.local_costmap = nullptr;
  EXPECT_EQ(Check(in).code(), "no_costmap");
  in = Input(std::nan(""), 0.0);
  EXPECT_EQ(Check(in).code(), "invalid_input");
  in = Input(0.5, 0.0);
  in.footprint.half_width = 0;
  EXPECT_EQ(Check(in).code(), "invalid_input");
}

TEST_F(SafetyGateTest, ObstacleWithinTheStoppingDistanceStopsButFartherPasses) {
  // At 1 m/s: 1.0 * 0.4 + 1 / (2 * 0.6) = 1.23 m.
  WallAcross(map_, 0.9);
  SafetyVerdict v = Check(Input(1.0, 0.0));
  EXPECT_EQ(v.code(), "obstacle_ahead");
  EXPECT_TRUE(v.command.IsZero());
  EXPECT_TRUE(v.stopped());
  EXPECT_NEAR(v.stopping_distance_m, 1.0 * 0.4 + 1.0 / 1.2, 1e-9);
  EXPECT_NE(v.message.find("ahead"), std::string::npos);
  // At 0.3 m/s the same wall is beyond the 0.2 m stopping distance.
  EXPECT_EQ(Check(Input(0.3, 0.0)).reason, SafetyReason::kOk);

  map_ = FreeMap();
  WallAcross(map_, 1.4);
  v = Check(Input(1.0, 0.0));
  EXPECT_EQ(v.reason, SafetyReason::kOk);
  EXPECT_EQ(v.command, (Twist{1.0, 0.0}));
  EXPECT_NEAR(v.clearance_m, 1.4, 0.05);
}

TEST_F(SafetyGateTest, TheArcIsSweptNotTheStraightLine) {
  // A box 0.8 m ahead and 0.9 m to the left: a straight line misses it, a left arc does not.
  Wall(map_, {1.2, 0.8}, {1.6, 0.8});
  Wall(map_, {1.2, 1.0}, {1.6, 1.0});
  EXPECT_EQ(Check(Input(1.0, 0.0)).reason, SafetyReason::kOk);
  EXPECT_EQ(Check(Input(1.0, 0.8)).code(), "obstacle_ahead");
  EXPECT_EQ(Check(Input(1.0, -0.8)).reason, SafetyReason::kOk);
}

TEST_F(SafetyGateTest, AMeasuredSpeedAboveTheCommandLengthensTheStoppingDistance) {
  WallAcross(map_, 0.9);
  SafetyInput in = Input(0.2, 0.0);
  EXPECT_EQ(Check(in).reason, SafetyReason::kOk);
  in.velocity.linear = 1.0;  // still rolling fast: the chair cannot stop within 0.9 m
  EXPECT_EQ(Check(in).code(), "obstacle_ahead");
}

TEST_F(SafetyGateTest, ReversingChecksBehind) {
  WallAcross(map_, -0.9);
  const SafetyVerdict v = Check(Input(-1.0, 0.0));
  EXPECT_EQ(v.code(), "obstacle_ahead");
  EXPECT_NE(v.message.find("behind"), std::string::npos);
  EXPECT_EQ(Check(Input(1.0, 0.0)).reason, SafetyReason::kOk);
}

TEST_F(SafetyGateTest, TurningOnTheSpotNextToAWallStopsWhenTheCornersWouldHit) {
  // 10 cm from the side: the corners (0.63 m from the axle) would swing into the wall.
  WallLeft(map_, 0.10);
  for (double w : {0.5, -0.5}) {
    const SafetyVerdict v = Check(Input(0.0, w));
    EXPECT_EQ(v.code(), "obstacle_ahead") << w;
    EXPECT_NE(v.message.find("turn"), std::string::npos);
  }
  // Driving straight along it is fine.
  EXPECT_NE(Check(Input(0.3, 0.0)).code(), "obstacle_ahead");
  // 40 cm from the side the corners clear it.
  map_ = FreeMap();
  WallLeft(map_, 0.40);
  EXPECT_EQ(Check(Input(0.0, 0.5)).reason, SafetyReason::kOk);
}

TEST_F(SafetyGateTest, MovingAwayFromAVeryCloseObstacleIsAllowed) {
  WallAcross(map_, 0.01);  // the chair stopped against it (cell centres 1 cm inside the edge)
  EXPECT_EQ(Check(Input(0.2, 0.0)).code(), "obstacle_ahead");
  SafetyVerdict v = Check(Input(-0.2, 0.0));
  EXPECT_FALSE(v.stopped()) << v.code();
  EXPECT_EQ(v.command, (Twist{-0.2, 0.0}));
  // Faster is capped, not refused.
  v = Check(Input(-0.8, 0.0));
  EXPECT_EQ(v.code(), "limited_near_obstacle");
  EXPECT_DOUBLE_EQ(v.command.linear, -options_.near_obstacle_speed);
  // But backing away must not run into something behind within the stopping distance.
  WallAcross(map_, -0.1);
  EXPECT_EQ(Check(Input(-0.3, 0.0)).code(), "obstacle_ahead");
}

TEST_F(SafetyGateTest, AChairBesideAWallCanDriveAlongItButNotTowardIt) {
  WallLeft(map_, 0.03);  // cell centres 4.5 cm from the side: within the padded rectangle
  EXPECT_FALSE(Check(Input(0.2, 0.0)).stopped());
  EXPECT_FALSE(Check(Input(-0.2, 0.0)).stopped());
  EXPECT_EQ(Check(Input(0.2, 0.5)).code(), "obstacle_ahead");
  EXPECT_EQ(Check(Input(0.0, -0.5)).code(), "obstacle_ahead");
}

TEST_F(SafetyGateTest, ACellAlreadyUnderTheChairBlocksOnlyMotionsThatGoDeeper) {
  // A (spurious or real) obstacle cell 20 cm inside the front edge.
  map_.at(*map_.WorldToCell({kChair.front - 0.2, 0.0})) = kLethalCost;
  EXPECT_EQ(Check(Input(0.2, 0.0)).code(), "obstacle_ahead");
  EXPECT_FALSE(Check(Input(-0.2, 0.0)).stopped());
  // Backing away does not excuse new contacts.
  WallAcross(map_, -0.05);
  EXPECT_EQ(Check(Input(-0.2, 0.0)).code(), "obstacle_ahead");
}

TEST_F(SafetyGateTest, SlowZoneCapsSpeedAndKeepsTheArc) {
  SafetyInput in = Input(1.0, 0.4);
  in.zone_speed_limit = 0.5;
  SafetyVerdict v = Check(in);
  EXPECT_EQ(v.code(), "limited_slow_zone");
  EXPECT_FALSE(v.stopped());
  EXPECT_DOUBLE_EQ(v.command.linear, 0.5);
  EXPECT_DOUBLE_EQ(v.command.angular, 0.2);
  EXPECT_FALSE(v.message.empty());
  in.zone_speed_limit = 1.2;
  EXPECT_EQ(Check(in).reason, SafetyReason::kOk);
  in.zone_speed_limit = 0.0;
  v = Check(in);
  EXPECT_TRUE(v.command.IsZero());
  EXPECT_TRUE(v.stopped());
  EXPECT_EQ(v.code(), "limited_slow_zone");
}

TEST_F(SafetyGateTest, NearAnObstacleSpeedAndTurnRateAreCapped) {
  WallLeft(map_, 0.15);  // inside the default 0.2 m
  SafetyVerdict v = Check(Input(1.0, 0.0));
  EXPECT_EQ(v.code(), "limited_near_obstacle");
  EXPECT_DOUBLE_EQ(v.command.linear, options_.near_obstacle_speed);
  EXPECT_NEAR(v.clearance_m, 0.15, 0.03);
  // Turning on the spot with a wall 0.18 m ahead: the corners' circle stays clear of it.
  map_ = FreeMap();
  WallAcross(map_, 0.18);
  v = Check(Input(0.0, -1.2));
  EXPECT_EQ(v.code(), "limited_near_obstacle");
  EXPECT_DOUBLE_EQ(v.command.angular, -options_.near_obstacle_turn_rate);
}

TEST_F(SafetyGateTest, AbsoluteLimitsCap) {
  const SafetyVerdict v = Check(Input(2.4, 0.0));
  EXPECT_EQ(v.code(), "limited_max_speed");
  EXPECT_DOUBLE_EQ(v.command.linear, 1.6);
}

TEST_F(SafetyGateTest, ZeroAlwaysPasses) {
  WallAcross(map_, 0.0);
  EXPECT_EQ(Check(Input(0.0, 0.0)).reason, SafetyReason::kOk);
}

TEST(SafetyGateOptionsTest, DefaultsAreValid) { EXPECT_TRUE(SafetyGateOptions{}.Validate().ok()); }

TEST(SafetyGateOptionsTest, NoSettingTurnsTheGateOff) {
  auto refused = [](auto change) {
    SafetyGateOptions o;
    change(o);
    return !o.Validate().ok();
  };
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_camera_age_s = 0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_odometry_age_s = 0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_localization_age_s = 0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_camera_age_s = 1e9; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_camera_age_s = INFINITY; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.max_odometry_age_s = std::nan(""); }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.latency_s = 0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.braking_decel = 0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.braking_decel = 100; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.footprint_padding = -0.1; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) { o.near_obstacle_speed = 2.0; }));
  EXPECT_TRUE(refused([](SafetyGateOptions& o) {
    o.max_speed = 0.2;
    o.near_obstacle_speed = 0.3;
  }));
}

TEST_F(SafetyGateTest, InvalidOptionsStopTheChair) {
  options_.max_camera_age_s = 0;
  const SafetyVerdict v = Check(Input(0.5, 0.0));
  EXPECT_EQ(v.code(), "invalid_options");
  EXPECT_TRUE(v.command.IsZero());
}

TEST(SafetyReasonTest, CodesAreDistinctSnakeCase) {
  std::set<std::string> seen;
  for (int r = 0; r <= static_cast<int>(SafetyReason::kLimitedMaxSpeed); ++r) {
    const std::string code(SafetyReasonCode(static_cast<SafetyReason>(r)));
    EXPECT_TRUE(seen.insert(code).second) << code;
    for (char c : code) EXPECT_TRUE((c >= 'a' && c <= 'z') || c == '_') << code;
  }
}

}  // namespace
}  // namespace autochair::nav::executive
