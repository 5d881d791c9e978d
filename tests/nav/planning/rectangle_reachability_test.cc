#include "tests/nav/planning/rectangle_reachability.h"

#include <gtest/gtest.h>

#include "tests/nav/planning/ascii_map.h"

namespace autochair::nav::planning::testing {
namespace {

// Two 2.1 m rooms side by side, 0.15 m per character, the wall between them with a doorway of
// `door_chars` characters.
costmap::Costmap TwoRooms(int door_chars) {
  std::string inside(30, '.');
  inside.front() = inside.back() = '#';
  std::vector<std::string> rows(20, inside);
  rows.front() = rows.back() = std::string(30, '#');
  for (int r = 1; r < 19; ++r) rows[r][14] = '#';
  for (int r = 10 - door_chars / 2; r < 10 - door_chars / 2 + door_chars; ++r) rows[r][14] = '.';
  return InflatedAscii(rows, 0.15);
}

TEST(RectangleReachabilityTest, ThroughADoorThatFitsOnly) {
  const Pose2 left(1.0, 1.5, 0.0), right(3.5, 1.5, 1.0), right_too(3.0, 0.8, -2.0);
  const costmap::Costmap wide = TwoRooms(6);  // 0.9 m
  const RectangleReachability open(wide, DefaultFootprint(), DefaultProfile());
  EXPECT_TRUE(open.OnLattice(left));
  EXPECT_TRUE(open.Connected(left, right));
  EXPECT_TRUE(open.Connected(right, left));
  const costmap::Costmap narrow = TwoRooms(4);  // 0.6 m
  const RectangleReachability shut(narrow, DefaultFootprint(), DefaultProfile());
  EXPECT_FALSE(shut.Connected(left, right));
  EXPECT_TRUE(shut.Connected(right, right_too));
  EXPECT_GE(shut.components(), 2);
}

TEST(RectangleReachabilityTest, APoseWhereTheChairDoesNotFitIsOffTheLattice) {
  const costmap::Costmap map = TwoRooms(6);
  const RectangleReachability reach(map, DefaultFootprint(), DefaultProfile());
  // 0.45 m from the middle wall, beside the doorway: free heading along the wall, not facing it.
  EXPECT_TRUE(reach.OnLattice(Pose2(1.65, 0.9, M_PI / 2)));
  EXPECT_FALSE(reach.OnLattice(Pose2(1.65, 0.9, 0.0)));
  EXPECT_FALSE(reach.Connected(Pose2(1.65, 0.9, 0.0), Pose2(1.0, 1.5, 0.0)));
  EXPECT_TRUE(reach.Connected(Pose2(1.65, 0.9, M_PI / 2), Pose2(1.0, 1.5, 0.0)));
  EXPECT_FALSE(reach.OnLattice(Pose2(-1.0, 1.0, 0.0)));  // off the map
}

}  // namespace
}  // namespace autochair::nav::planning::testing
