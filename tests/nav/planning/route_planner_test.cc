#include "nav/planning/route_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nav/planning/ascii_map.h"

namespace autochair::nav::planning {
namespace {

using testing::DefaultFootprint;
using testing::DefaultProfile;
using testing::InflatedAscii;

constexpr double kCell = 0.05;  // m per character and per cell

// An 8 m × 6 m floor: a 2 m corridor (y 3.0–5.0) above a room (y 0.1–2.9), joined by a door
// of `door_m` in the 0.1 m wall between them, from x = 4.0.
std::vector<std::string> CorridorAndRoom(double door_m, bool leaf = false) {
  const int w = 160, h = 120;
  std::vector<std::string> rows(h, std::string(w, ' '));
  auto wall = [&](double x0, double y0, double x1, double y1) {
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double x = (c + 0.5) * kCell, y = (h - r - 0.5) * kCell;
        if (x >= x0 && x <= x1 && y >= y0 && y <= y1) rows[r][c] = '#';
      }
    }
  };
  wall(0, 0, 8, 0.1);
  wall(0, 5.0, 8, 6);  // the corridor's north wall, and solid beyond
  wall(0, 0, 0.1, 6);
  wall(7.9, 0, 8, 6);
  wall(0, 2.9, 4.0, 3.0);
  wall(4.0 + door_m, 2.9, 8, 3.0);
  // A leaf hinged at the door's east jamb, open 90° into the corridor: no room to turn on the
  // spot in front of the door.
  if (leaf) wall(4.0 + door_m, 3.0, 4.05 + door_m, 3.0 + door_m);
  return rows;
}

RoutePlanner MakePlanner(PassageOptions passage = {}) {
  LaneOptions lane;
  lane.side = "none";  // the straight runs alone
  return RoutePlanner(GlobalPlannerOptions{}, lane, passage, DefaultFootprint(), DefaultProfile());
}

// Where a pose is along and across a passage's axis, m.
Eigen::Vector2d AlongAcross(const NarrowPassage& p, const Pose2& pose) {
  const Eigen::Vector2d v = pose.translation() - p.centre;
  return {v.dot(p.axis), p.axis.x() * v.y() - p.axis.y() * v.x()};
}

TEST(RoutePlannerTest, RunsStraightAndCentredThroughADoor) {
  const auto map = InflatedAscii(CorridorAndRoom(0.85), kCell);
  RoutePlanner planner = MakePlanner();
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(4.4, 1.2, -M_PI / 2));
  ASSERT_TRUE(result.ok()) << result.status.message();
  ASSERT_EQ(planner.passages().size(), 1u);
  const NarrowPassage& door = planner.passages().front();
  EXPECT_NEAR(door.centre.x(), 4.0 + 0.85 / 2, 0.03);
  EXPECT_NEAR(door.centre.y(), 2.95, 0.05);
  EXPECT_NEAR(door.width_m, 0.85, 0.06);
  EXPECT_GT(door.axis.dot(Eigen::Vector2d(0, -1)), 0.999);

  int on_run = 0;
  for (const Pose2& pose : result.path.poses) {
    EXPECT_FALSE(costmap::FootprintInCollision(map, pose, DefaultFootprint())) << pose;
    const Eigen::Vector2d aa = AlongAcross(door, pose);
    if (std::abs(aa.x()) > PassageOptions{}.approach_m - 0.05) continue;
    ++on_run;
    EXPECT_NEAR(aa.y(), 0.0, 0.02) << pose;
    EXPECT_NEAR(std::remainder(pose.yaw() + M_PI / 2, 2 * M_PI), 0.0, 0.05) << pose;
  }
  EXPECT_GT(on_run, 30);  // 1.9 m of straight run at 5 cm spacing
  EXPECT_EQ(result.path.poses.front(), Pose2(1.0, 4.0, 0.0));
  EXPECT_EQ(result.path.poses.back(), Pose2(4.4, 1.2, -M_PI / 2));
}

TEST(RoutePlannerTest, SwingsIntoTheRunWhereALeafLeavesNoRoomToTurn) {
  const auto map = InflatedAscii(CorridorAndRoom(0.85, /*leaf=*/true), kCell);
  RoutePlanner planner = MakePlanner();
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(4.4, 1.2, -M_PI / 2));
  ASSERT_TRUE(result.ok()) << result.status.message();
  ASSERT_EQ(planner.passages().size(), 1u);
  const NarrowPassage& door = planner.passages().front();
  const auto& poses = result.path.poses;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_FALSE(costmap::FootprintInCollision(map, poses[i], DefaultFootprint())) << poses[i];
    // No turn on the spot anywhere near the door: headings change gradually along the way.
    const Eigen::Vector2d aa = AlongAcross(door, poses[i]);
    if (i == 0 || aa.norm() > 1.5 || i + 1 == poses.size()) continue;
    EXPECT_LT(std::abs(std::remainder(poses[i].yaw() - poses[i - 1].yaw(), 2 * M_PI)), 0.3)
        << poses[i - 1] << " -> " << poses[i];
  }
  // Still square and centred through the frame.
  for (const Pose2& pose : poses) {
    const Eigen::Vector2d aa = AlongAcross(door, pose);
    if (std::abs(aa.x()) > 0.5) continue;
    EXPECT_NEAR(aa.y(), 0.0, 0.02) << pose;
  }
}

TEST(RoutePlannerTest, OnTheApproachAlreadyGoesOnRatherThanBack) {
  const auto map = InflatedAscii(CorridorAndRoom(0.85), kCell);
  RoutePlanner planner = MakePlanner();
  const Pose2 start(4.43, 3.6, -M_PI / 2 + 0.1);  // 0.65 m before the door, nearly square
  const PlanResult result = planner.Plan(map, start, Pose2(4.4, 1.2, -M_PI / 2));
  ASSERT_TRUE(result.ok()) << result.status.message();
  ASSERT_EQ(planner.passages().size(), 1u);
  // Every pose is further along than the one before until well past the door.
  double last = -1e9;
  for (const Pose2& pose : result.path.poses) {
    const double along = AlongAcross(planner.passages().front(), pose).x();
    if (along > 1.0) break;
    EXPECT_GE(along, last - 1e-9) << pose;
    last = along;
  }
}

TEST(RoutePlannerTest, AGoalJustBeyondTheDoorEndsTheStraightRun) {
  const auto map = InflatedAscii(CorridorAndRoom(0.85), kCell);
  RoutePlanner planner = MakePlanner();
  const Pose2 goal(4.43, 2.2, -M_PI / 2);  // 0.75 m past the door line
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), goal);
  ASSERT_TRUE(result.ok()) << result.status.message();
  ASSERT_EQ(planner.passages().size(), 1u);
  EXPECT_EQ(result.path.poses.back(), goal);
  for (const Pose2& pose : result.path.poses) {
    const Eigen::Vector2d aa = AlongAcross(planner.passages().front(), pose);
    if (aa.x() > -0.9) {
      EXPECT_NEAR(aa.y(), 0.0, 0.03) << pose;
    }
  }
}

TEST(RoutePlannerTest, LeavesWideOpeningsAndCorridorsAsPlanned) {
  const auto map = InflatedAscii(CorridorAndRoom(2.0), kCell);
  RoutePlanner planner = MakePlanner();
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(5.0, 1.2, -M_PI / 2));
  ASSERT_TRUE(result.ok()) << result.status.message();
  EXPECT_TRUE(planner.passages().empty());
  // The same as the global planner's own path.
  GlobalPlanner global(GlobalPlannerOptions{}, DefaultFootprint(), DefaultProfile());
  const PlanResult plain = global.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(5.0, 1.2, -M_PI / 2));
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(result.path.poses.size(), plain.path.poses.size());
}

TEST(RoutePlannerTest, AlignmentOffIsTheGlobalPlannersPath) {
  PassageOptions off;
  off.align = false;
  const auto map = InflatedAscii(CorridorAndRoom(0.85), kCell);
  RoutePlanner planner = MakePlanner(off);
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(4.4, 1.2, -M_PI / 2));
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(planner.passages().empty());
}

TEST(RoutePlannerTest, FailsLikeTheGlobalPlanner) {
  const auto map = InflatedAscii(CorridorAndRoom(0.5), kCell);  // narrower than the chair
  RoutePlanner planner = MakePlanner();
  const PlanResult result = planner.Plan(map, Pose2(1.0, 4.0, 0.0), Pose2(4.4, 1.2, -M_PI / 2));
  EXPECT_EQ(result.status.code(), kNoPath);
}

}  // namespace
}  // namespace autochair::nav::planning
