// Scenario tests of the whole navigation stack in lockstep simulation (issue 5).
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/world_map.h"
#include "nav/costmap/zone_layer.h"
#include "nav/executive/safety_gate.h"
#include "tests/server/runtime/nav_scenario.h"

namespace autochair::server::testing {
namespace {

using nav::executive::MissionState;

}  // namespace
}  // namespace autochair::server::testing

namespace autochair::server::testing {
namespace {

std::string RoomWorld(const std::string& extra = "", const std::string& tag = "room") {
  return WriteWorld(tag, R"({"format": "autochair-world/1", "name": "room",
    "walls": [{"from": [0, 0], "to": [10, 0]}, {"from": [10, 0], "to": [10, 10]},
              {"from": [10, 10], "to": [0, 10]}, {"from": [0, 10], "to": [0, 0]}])" +
                             extra + R"(,
    "starts": [{"name": "middle", "pose": [2, 5, 0]}]})");
}

TEST(NavScenarioTest, CrossesAnEmptyRoom) {
  NavScenario run(RoomWorld());
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(8, 6, 1.57));
  ASSERT_TRUE(run.RunUntilMissionEnds(60.0));
  EXPECT_EQ(run.state().nav.mission, MissionState::kArrived) << run.state().nav.failure.ToString();
  EXPECT_EQ(run.contacts(), 0) << run.last_contact();
}

}  // namespace
}  // namespace autochair::server::testing

namespace autochair::server::testing {
namespace {

// A 12 m x 10 m hall split by a wall with two gaps: the short way through the near gap, the
// long way round through the far one.
std::string TwoWayWorld(const std::string& extra = "") {
  return WriteWorld("twoway", R"({"format": "autochair-world/1", "name": "two ways",
    "walls": [{"from": [0, 0], "to": [12, 0]}, {"from": [12, 0], "to": [12, 10]},
              {"from": [12, 10], "to": [0, 10]}, {"from": [0, 10], "to": [0, 0]},
              {"from": [6, 0], "to": [6, 3.5]}, {"from": [6, 5.5], "to": [6, 8]}])" +
                                  extra + R"(,
    "starts": [{"name": "west", "pose": [3, 4.5, 0]}]})");
}

TEST(NavScenarioTest, AGoalInsideAWallFailsAtOnce) {
  NavScenario run(RoomWorld());
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(10.0, 5.0, 0.0));  // on the east wall
  ASSERT_TRUE(run.RunUntilMissionEnds(1.0));
  EXPECT_EQ(run.state().nav.mission, MissionState::kFailed);
  EXPECT_EQ(run.state().nav.failure.code(), "goal_occupied");
  EXPECT_EQ(run.sim().true_speed(), 0.0);
}

TEST(NavScenarioTest, AnUnknownDestinationIsRefused) {
  NavScenario run(RoomWorld());
  ASSERT_TRUE(run.ok());
  run.GoTo("the moon");
  run.RunFor(0.5);
  ASSERT_FALSE(run.state().nav.events.empty());
  EXPECT_EQ(run.state().nav.events.back().code, "unknown_destination");
  EXPECT_EQ(run.state().nav.mission, MissionState::kIdle);
}

TEST(NavScenarioTest, APersonSteppingIntoThePathIsNotTouched) {
  // The person waits beside the chair's way, steps into it when the chair's front is 1.5 m
  // away, and stands there.
  NavScenario run(RoomWorld(R"(, "people": [{"name": "walker", "radius": 0.25,
      "path": [[5.0, 3.8], [5.0, 5.0]], "speed": 1.0, "start_s": 2.3, "wait_s": 60}])"));
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(8.5, 5.0, 0.0));
  ASSERT_TRUE(run.RunUntilMissionEnds(60.0));
  EXPECT_EQ(run.contacts(), 0) << run.last_contact();
  EXPECT_EQ(run.state().nav.mission, MissionState::kArrived) << run.state().nav.failure.ToString();
}

TEST(NavScenarioTest, ACorridorBlockedForGoodEndsInBlockedAfterBoundedRecovery) {
  // The map says the gap is open; in the world a crate fills it.
  Config config;
  const std::string map_world = WriteWorld("map", R"({"format": "autochair-world/1",
    "name": "corridor as mapped",
    "walls": [{"from": [0, 0], "to": [12, 0]}, {"from": [0, 2], "to": [12, 2]},
              {"from": [0, 0], "to": [0, 2]}, {"from": [12, 0], "to": [12, 2]}],
    "starts": [{"name": "west", "pose": [1, 1, 0]}]})");
  config.nav.map_world = map_world;
  NavScenario run(WriteWorld("world", R"({"format": "autochair-world/1", "name": "corridor",
    "walls": [{"from": [0, 0], "to": [12, 0]}, {"from": [0, 2], "to": [12, 2]},
              {"from": [0, 0], "to": [0, 2]}, {"from": [12, 0], "to": [12, 2]}],
    "boxes": [{"center": [6, 1], "size": [0.6, 1.9], "z": [0, 1.2], "name": "crates"}],
    "starts": [{"name": "west", "pose": [1, 1, 0]}]})"),
                  config);
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(11, 1, 0));
  ASSERT_TRUE(run.RunUntilMissionEnds(120.0));
  EXPECT_EQ(run.state().nav.mission, MissionState::kFailed);
  EXPECT_EQ(run.state().nav.failure.code(), "blocked");
  EXPECT_EQ(run.contacts(), 0) << run.last_contact();
  EXPECT_LT(run.sim().true_pose().x(), 6.0);
  int recoveries = 0;
  for (const auto& e : run.state().nav.events) recoveries += e.code == "backing_up";
  EXPECT_EQ(recoveries, nav::executive::NavigatorOptions{}.max_recoveries);
}

TEST(NavScenarioTest, AMapCorrectedUnderARunningGoalIsReplanned) {
  NavScenario run(TwoWayWorld());
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(9, 4.5, 0));
  run.RunFor(1.0);
  ASSERT_TRUE(run.state().nav.path);
  const auto through_gap = [](const std::vector<nav::Pose2>& path, double y_lo, double y_hi) {
    for (const auto& p : path) {
      if (std::abs(p.x() - 6.0) < 0.1 && p.y() > y_lo && p.y() < y_hi) return true;
    }
    return false;
  };
  EXPECT_TRUE(through_gap(*run.state().nav.path, 3.5, 5.5));
  // A caregiver draws the near gap shut on the map.
  auto corrected = hw::sim::LoadWorld(TwoWayWorld(R"(, "boxes": [{"center": [6, 4.5],
      "size": [0.12, 2.0], "z": [0, 2.4], "name": "drawn wall"}])"));
  ASSERT_TRUE(corrected.ok()) << corrected.status().ToString();
  run.Post(SetMapCommand{
      std::make_shared<const nav::Grid>(hw::sim::WorldOccupancyGrid(*corrected, nav::ChairModel{})),
      2, "caregiver"});
  run.RunFor(0.5);
  ASSERT_TRUE(run.state().nav.path);
  EXPECT_FALSE(through_gap(*run.state().nav.path, 3.5, 5.5));
  EXPECT_TRUE(through_gap(*run.state().nav.path, 8.0, 10.0));
  ASSERT_TRUE(run.RunUntilMissionEnds(120.0));
  EXPECT_EQ(run.state().nav.mission, MissionState::kArrived) << run.state().nav.failure.ToString();
  EXPECT_EQ(run.contacts(), 0) << run.last_contact();
}

TEST(NavScenarioTest, AKeepOutZoneAcrossTheShortestRouteIsGoneRound) {
  NavScenario run(TwoWayWorld());
  ASSERT_TRUE(run.ok());
  nav::costmap::Zone zone;
  zone.kind = nav::costmap::Zone::Kind::kKeepOut;
  zone.polygon = {{5.0, 3.4}, {7.0, 3.4}, {7.0, 5.6}, {5.0, 5.6}};
  zone.name = "wet floor";
  run.Post(SetZonesCommand{{zone}, "caregiver"});
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(9, 4.5, 0));
  run.RunFor(1.0);
  ASSERT_TRUE(run.state().nav.path);
  for (const auto& p : *run.state().nav.path) {
    EXPECT_FALSE(nav::costmap::PolygonContains(zone.polygon, p.translation())) << p;
  }
  ASSERT_TRUE(run.RunUntilMissionEnds(120.0));
  EXPECT_EQ(run.state().nav.mission, MissionState::kArrived) << run.state().nav.failure.ToString();
  EXPECT_EQ(run.contacts(), 0) << run.last_contact();
}

TEST(NavScenarioTest, CameraFramesStoppingStopTheChairWithinTwoTicks) {
  NavScenario run(RoomWorld());
  ASSERT_TRUE(run.ok());
  run.RunFor(1.0);
  run.GoTo(nav::Pose2(8.5, 8.5, 0));
  run.RunFor(2.0);
  ASSERT_GT(run.state().cmd_vel->value.linear, 0.1);
  run.camera().SetUnplugged(true);
  const nav::Time last_frame = run.state().perception->stamp;
  const double limit = nav::executive::SafetyGateOptions{}.max_camera_age_s;
  // Ticks until the newest frame is older than the limit: the gate must already say stop.
  ASSERT_TRUE(run.RunUntil(
      [&](const RuntimeState& s) { return nav::ToSeconds(s.now - last_frame) > limit; }, 2.0));
  int ticks = 0;
  while (run.state().cmd_vel->value.linear != 0.0 && ticks < 5) {
    run.RunFor(0.1);
    ++ticks;
  }
  EXPECT_LE(ticks, 2);
  EXPECT_EQ(run.state().nav.gate_reason, "stale_camera");
  run.RunFor(3.0);
  EXPECT_EQ(run.sim().true_speed(), 0.0);
}

TEST(NavScenarioTest, RandomisedAvoidanceHasNoContacts) {
  // 100 trials, fixed seed: a box dropped somewhere on the straight way across the room; the
  // chair goes round it or stops, and never touches it.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> along(3.8, 5.5), across(-0.6, 0.6), size(0.2, 0.6);
  int arrived = 0;
  const int trials = 100;
  for (int i = 0; i < trials; ++i) {
    const double x = along(rng), y = 5.0 + across(rng), s = size(rng);
    std::ostringstream box;
    box << R"(, "boxes": [{"center": [)" << x << ", " << y << R"(], "size": [)" << s << ", " << s
        << R"(], "z": [0, 0.9], "name": "obstacle"}])";
    Config config;
    config.nav.map_world = RoomWorld("", "map");  // the map does not know the box
    config.sim.seed = i + 1;
    NavScenario run(RoomWorld(box.str(), "world"), config);
    ASSERT_TRUE(run.ok());
    run.RunFor(0.5);
    run.GoTo(nav::Pose2(7.5, 5.0, 0.0));
    run.RunUntilMissionEnds(30.0);
    EXPECT_EQ(run.contacts(), 0) << "trial " << i << ": box at " << x << ", " << y << " size " << s
                                 << ": " << run.last_contact();
    arrived += run.state().nav.mission == MissionState::kArrived;
  }
  // Most boxes leave room to pass; the test's claim is about contacts.
  std::cerr << arrived << " of " << trials << " trials arrived\n";
}

}  // namespace
}  // namespace autochair::server::testing
