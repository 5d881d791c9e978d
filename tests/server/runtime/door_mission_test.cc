#include "server/runtime/stages/door_mission.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/time.h"

namespace autochair::server {
namespace {

using nav::executive::MissionState;

// A frame with no door in it: an empty cloud and a scan that reads `ahead_m` in every bin of
// the camera's 70 degrees (unknown elsewhere).
nav::perception::PerceptionFrame Frame(nav::Time stamp, float ahead_m) {
  nav::perception::PerceptionFrame f;
  f.stamp = stamp;
  f.scan.angle_min = -static_cast<float>(M_PI);
  f.scan.angle_increment = static_cast<float>(M_PI / 180);
  f.scan.range_max = 4.5f;
  f.scan.ranges.assign(360, nav::perception::LaserScan::kUnknown);
  for (int i = 180 - 35; i <= 180 + 35; ++i) f.scan.ranges[static_cast<std::size_t>(i)] = ahead_m;
  return f;
}

// A local costmap around the origin, all free or all unknown.
nav::costmap::Costmap Local(nav::costmap::Cost fill) {
  return nav::costmap::Costmap(Eigen::Vector2d(-2, -2), 0.05, 80, 80, fill);
}

// The drive requests over `seconds` of looking for a door that is not there (10 Hz).
std::vector<nav::Twist> Look(DoorMission& m, float ahead_m, const nav::costmap::Costmap& local,
                             double seconds) {
  std::vector<nav::Twist> out;
  const nav::Pose2 pose;  // the chair does not move in this test
  m.Start(nav::TimeFromSeconds(0));
  for (int k = 1; k <= static_cast<int>(seconds * 10); ++k) {
    const nav::Time now = nav::TimeFromSeconds(0.1 * k);
    m.OnFrame(Frame(now, ahead_m), pose);
    const DoorMission::Step step = m.Tick(now, pose, MissionState::kIdle, {}, &local);
    out.push_back(step.twist.value_or(nav::Twist{}));
  }
  return out;
}

TEST(DoorMissionTest, BacksUpOnlyWhenTooNearTheWallAhead) {
  const DoorMissionOptions o;
  DoorMission mission(o, nav::ChairModel{});
  const auto near = Look(mission, 1.0f, Local(nav::costmap::kNoInformation), 3.0);
  // Standing still while it looks, then backing up slowly.
  EXPECT_EQ(near.front().linear, 0.0);
  EXPECT_NEAR(near.back().linear, -o.back_up_speed, 1e-9);
  // Far from the wall ahead it does not back up blind...
  for (const nav::Twist& t : Look(mission, 2.0f, Local(nav::costmap::kNoInformation), 6.0)) {
    EXPECT_EQ(t.linear, 0.0);
  }
  // ... but it does when most of the view looks through an opening (a wide door at 1 m).
  EXPECT_NEAR(
      Look(mission, nav::perception::LaserScan::kClear, Local(nav::costmap::kNoInformation), 3.0)
          .back()
          .linear,
      -o.back_up_speed, 1e-9);
  // A wall 3 m away is not an opening.
  for (const nav::Twist& t : Look(mission, 3.0f, Local(nav::costmap::kNoInformation), 6.0)) {
    EXPECT_EQ(t.linear, 0.0);
  }
}

TEST(DoorMissionTest, LooksToTheSidesOnlyWhereTheTurnIsKnownFree) {
  const DoorMissionOptions o;
  DoorMission mission(o, nav::ChairModel{});
  // Nothing known around the chair (no map, nothing seen beside it): it never turns.
  for (const nav::Twist& t : Look(mission, 2.0f, Local(nav::costmap::kNoInformation), 6.0)) {
    EXPECT_EQ(t.angular, 0.0);
  }
  // Known free all round: it turns left first, then right.
  const auto turns = Look(mission, 2.0f, Local(nav::costmap::kFreeCost), 4.0);
  double first = 0.0;
  for (const nav::Twist& t : turns) {
    if (t.angular != 0.0) {
      first = t.angular;
      break;
    }
  }
  EXPECT_NEAR(first, o.sweep_speed, 1e-9);
}

TEST(DoorMissionTest, WithoutADoorItGivesUpAndSaysWhy) {
  const DoorMissionOptions o;
  DoorMission mission(o, nav::ChairModel{});
  const nav::costmap::Costmap local = Local(nav::costmap::kNoInformation);
  mission.Start(nav::TimeFromSeconds(0));
  const nav::Pose2 pose;
  bool failed = false;
  for (int k = 1; k <= 400 && !failed; ++k) {
    const nav::Time now = nav::TimeFromSeconds(0.1 * k);
    mission.OnFrame(Frame(now, 2.0f), pose);
    for (const auto& e : mission.Tick(now, pose, MissionState::kIdle, {}, &local).events) {
      if (e.code == "door_lost") failed = true;
    }
  }
  EXPECT_TRUE(failed);
  EXPECT_EQ(mission.status().failure, "door_lost");
}

}  // namespace
}  // namespace autochair::server
