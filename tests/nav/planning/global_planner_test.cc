#include "nav/planning/global_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nav/core/angle.h"
#include "tests/nav/planning/ascii_map.h"
#include "tests/nav/planning/reference_dijkstra.h"

namespace autochair::nav::planning {
namespace {

using costmap::Costmap;
using testing::DefaultFootprint;
using testing::DefaultProfile;
using ::testing::HasSubstr;
using testing::InflatedAscii;

PlanResult PlanOn(const Costmap& map, const Pose2& start, const Pose2& goal,
                  const GlobalPlannerOptions& options = {}) {
  GlobalPlanner planner(options, DefaultFootprint(), DefaultProfile(map.resolution()));
  return planner.Plan(map, start, goal);
}

// Every pose: the centre off inscribed and lethal cells, no lethal cell under the rectangle, and
// the least clearance (m) of the rectangle to a lethal cell.
double ExpectCollisionFree(const Costmap& map, const Path& path) {
  const costmap::DistanceField field = costmap::ComputeDistanceField(map);
  double least = std::numeric_limits<double>::infinity();
  for (const Pose2& p : path.poses) {
    const auto cell = map.WorldToCell(p.translation());
    EXPECT_TRUE(cell.has_value()) << p;
    if (!cell) continue;
    EXPECT_FALSE(costmap::IsInCollision(map.at(*cell))) << p;
    EXPECT_FALSE(costmap::FootprintInCollision(map, p, DefaultFootprint())) << p;
    least = std::min(least, costmap::FootprintClearance(field, p, DefaultFootprint()));
  }
  return least;
}

// Two 2.1 m rooms side by side, 0.15 m per character; the wall between them has a doorway of
// `door_chars` characters (6 = 0.9 m).
// A w × h character room with a one-character wall all round.
std::vector<std::string> WalledRoom(int w, int h) {
  std::string inside(w, '.');
  inside.front() = inside.back() = '#';
  std::vector<std::string> rows(h, inside);
  rows.front() = rows.back() = std::string(w, '#');
  return rows;
}

std::vector<std::string> TwoRooms(int door_chars) {
  std::vector<std::string> rows = WalledRoom(30, 20);
  for (int r = 1; r < 19; ++r) rows[r][14] = '#';
  for (int r = 10 - door_chars / 2; r < 10 - door_chars / 2 + door_chars; ++r) rows[r][14] = '.';
  return rows;
}
constexpr double kRoomChar = 0.15;

TEST(GlobalPlannerTest, DrivesThroughANinetyCentimetreDoor) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const Pose2 start(1.0, 1.5, 0.0), goal(3.5, 1.5, 0.0);
  const PlanResult r = PlanOn(map, start, goal);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  EXPECT_EQ(r.path.poses.front(), start);
  EXPECT_EQ(r.path.poses.back(), goal);
  EXPECT_GE(ExpectCollisionFree(map, r.path), 0.0);
  // It went through the doorway (x = 2.1..2.25 m, y = 1.05..1.95 m in the map).
  bool through = false;
  for (const Pose2& p : r.path.poses) {
    if (p.x() > 2.1 && p.x() < 2.25) {
      through = true;
      EXPECT_GT(p.y(), 1.05);
      EXPECT_LT(p.y(), 1.95);
      EXPECT_LT(std::abs(NormalizeAngle(p.yaw())), 0.35) << "crosses the doorway square-on";
    }
  }
  EXPECT_TRUE(through);
  EXPECT_NEAR(r.path.length, PolylineLength(r.path.poses), 1e-9);
}

TEST(GlobalPlannerTest, SixtyCentimetreDoorIsTooNarrow) {
  const Costmap map = InflatedAscii(TwoRooms(4), kRoomChar);
  const PlanResult r = PlanOn(map, Pose2(1.0, 1.5, 0.0), Pose2(3.5, 1.5, 0.0));
  EXPECT_EQ(r.status.code(), kNoPath);
  EXPECT_TRUE(r.path.poses.empty());
}

TEST(GlobalPlannerTest, EachFailureIsTyped) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const Pose2 ok_start(1.0, 1.5, 0.0), ok_goal(3.5, 1.5, 0.0);
  EXPECT_EQ(PlanOn(map, Pose2(-1, 1.5, 0), ok_goal).status.code(), kStartOutsideMap);
  EXPECT_EQ(PlanOn(map, Pose2(std::nan(""), 1.5, 0), ok_goal).status.code(), kStartOutsideMap);
  EXPECT_EQ(PlanOn(map, ok_start, Pose2(9, 1.5, 0)).status.code(), kGoalOutsideMap);
  // On the wall, and with the centre free but the rectangle's front on the middle wall.
  EXPECT_EQ(PlanOn(map, Pose2(0.05, 1.5, 0), ok_goal).status.code(), kStartOccupied);
  EXPECT_EQ(PlanOn(map, Pose2(1.7, 1.0, 0), ok_goal).status.code(), kStartOccupied);
  EXPECT_EQ(PlanOn(map, Pose2(1.7, 1.0, M_PI / 2), ok_goal).status.code(), "")
      << "the same place heading along the wall is free";
  EXPECT_EQ(PlanOn(map, ok_start, Pose2(2.15, 0.5, 0)).status.code(), kGoalOccupied);
  EXPECT_EQ(PlanOn(map, ok_start, Pose2(2.6, 0.6, M_PI)).status.code(), kGoalOccupied);
  const PlanResult closed = PlanOn(InflatedAscii(TwoRooms(0), kRoomChar), ok_start, ok_goal);
  EXPECT_EQ(closed.status.code(), kNoPath);
  EXPECT_THAT(closed.status.message(), HasSubstr("no traversable path"));
  GlobalPlannerOptions tight;
  tight.max_expansions = 10;
  const PlanResult timeout = PlanOn(map, ok_start, ok_goal, tight);
  EXPECT_EQ(timeout.status.code(), kTimeout);
  EXPECT_LE(timeout.stats.expansions, 10);
}

TEST(GlobalPlannerTest, UnknownCellsBlockUnlessAllowed) {
  std::vector<std::string> rows = WalledRoom(40, 16);
  for (int r = 1; r < 15; ++r) rows[r].replace(18, 4, "????");
  const Costmap map = InflatedAscii(rows);
  const Pose2 start(0.8, 0.8, 0), goal(3.2, 0.8, 0);
  EXPECT_EQ(PlanOn(map, start, goal).status.code(), kNoPath);
  EXPECT_EQ(PlanOn(map, Pose2(2.0, 0.8, 0), goal).status.code(), kStartOccupied);
  GlobalPlannerOptions allow;
  allow.allow_unknown = true;
  const PlanResult r = PlanOn(map, start, goal, allow);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  ExpectCollisionFree(map, r.path);
}

// A 10 m corridor, 2.4 m between its walls (0.1 m per character, walls 0.2 m thick).
std::vector<std::string> Corridor() {
  std::vector<std::string> rows = WalledRoom(100, 28);
  rows[1] = rows[26] = rows[0];
  return rows;
}

TEST(GlobalPlannerTest, CostAwarePathKeepsToTheCorridorCentre) {
  const Costmap map = InflatedAscii(Corridor());
  // Start and goal 0.6 m from the lower wall (y = 0.2); the centre line is y = 1.4.
  const Pose2 start(1.0, 0.8, 0), goal(9.0, 0.8, 0);
  const PlanResult aware = PlanOn(map, start, goal);
  ASSERT_TRUE(aware.ok()) << aware.status.ToString();
  ExpectCollisionFree(map, aware.path);
  GlobalPlannerOptions shortest;
  shortest.cost_weight = 0.0;
  const PlanResult blind = PlanOn(map, start, goal, shortest);
  ASSERT_TRUE(blind.ok()) << blind.status.ToString();
  double aware_worst = 0, blind_worst = 0;
  for (const Pose2& p : aware.path.poses) {
    if (p.x() > 3.5 && p.x() < 6.5) aware_worst = std::max(aware_worst, std::abs(p.y() - 1.4));
  }
  for (const Pose2& p : blind.path.poses) {
    if (p.x() > 3.5 && p.x() < 6.5) blind_worst = std::max(blind_worst, std::abs(p.y() - 1.4));
  }
  // Inflation is zero from 0.8 m off the wall cells' centres, i.e. within ±0.425 m of the centre.
  EXPECT_LT(aware_worst, 0.45);
  EXPECT_GT(blind_worst, 0.55);
  EXPECT_LT(blind.path.length, aware.path.length);
  EXPECT_NEAR(blind.path.length, 8.0, 0.05) << "the shortest path is the straight line";
}

TEST(GlobalPlannerTest, HeadingsFollowThePathAndPosesAreDense) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const Pose2 start(1.0, 1.2, 1.0), goal(3.4, 2.0, -2.0);
  GlobalPlannerOptions options;
  const PlanResult r = PlanOn(map, start, goal, options);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  EXPECT_EQ(r.stats.smoothing_level, 2);
  EXPECT_EQ(r.path.poses.front(), start);
  EXPECT_EQ(r.path.poses.back(), goal);
  for (std::size_t i = 1; i < r.path.poses.size(); ++i) {
    const Eigen::Vector2d step = r.path.poses[i].translation() - r.path.poses[i - 1].translation();
    EXPECT_LE(step.norm(), options.path_spacing + 1e-9);
    if (i + 1 < r.path.poses.size() && i > 1) {
      const double travel = std::atan2(step.y(), step.x());
      EXPECT_LT(std::abs(NormalizeAngle(r.path.poses[i].yaw() - travel)), 0.3) << i;
    }
  }
}

TEST(GlobalPlannerTest, SmoothingShortensTheGridPathSafely) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const Pose2 start(0.9, 0.7, 0.0), goal(3.5, 2.3, 0.0);
  GlobalPlannerOptions raw;
  raw.smooth = false;
  const PlanResult grid = PlanOn(map, start, goal, raw);
  const PlanResult smooth = PlanOn(map, start, goal);
  ASSERT_TRUE(grid.ok() && smooth.ok());
  EXPECT_EQ(grid.stats.smoothing_level, 0);
  EXPECT_LT(smooth.path.length, grid.path.length);
  EXPECT_GE(ExpectCollisionFree(map, grid.path), 0.0);
  EXPECT_GE(ExpectCollisionFree(map, smooth.path), 0.0);
}

TEST(GlobalPlannerTest, ShortestModeIsNoLongerThanDijkstra) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const Pose2 start(0.9, 0.7, 0.0), goal(3.5, 2.3, 0.0);
  GlobalPlannerOptions shortest;
  shortest.cost_weight = 0.0;
  shortest.heuristic_weight = 1.0;
  const PlanResult r = PlanOn(map, start, goal, shortest);
  ASSERT_TRUE(r.ok());
  testing::ReferenceDijkstra dijkstra;
  const auto ref = dijkstra.Search(map, *map.WorldToCell(start.translation()),
                                   *map.WorldToCell(goal.translation()));
  ASSERT_TRUE(ref.found);
  EXPECT_LE(r.path.length, ref.length + 0.1);
}

TEST(GlobalPlannerTest, StartAndGoalInOneCell) {
  const Costmap map = InflatedAscii(TwoRooms(6), kRoomChar);
  const PlanResult r = PlanOn(map, Pose2(1.0, 1.5, 0.0), Pose2(1.01, 1.51, 1.0));
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  ASSERT_EQ(r.path.poses.size(), 2u);
  EXPECT_EQ(r.path.poses.back(), Pose2(1.01, 1.51, 1.0));
}

TEST(GlobalPlannerTest, ReusedPlannerGivesTheSameAnswer) {
  const Costmap rooms = InflatedAscii(TwoRooms(6), kRoomChar);
  const Costmap closed = InflatedAscii(TwoRooms(0), kRoomChar);
  GlobalPlanner planner({}, DefaultFootprint(), DefaultProfile());
  const Pose2 start(0.9, 0.7, 0.0), goal(3.5, 2.3, 0.0);
  const PlanResult first = planner.Plan(rooms, start, goal);
  EXPECT_EQ(planner.Plan(closed, start, goal).status.code(), kNoPath);
  const PlanResult again = planner.Plan(rooms, start, goal);
  ASSERT_TRUE(first.ok() && again.ok());
  EXPECT_EQ(first.path.poses, again.path.poses);
}

}  // namespace
}  // namespace autochair::nav::planning
