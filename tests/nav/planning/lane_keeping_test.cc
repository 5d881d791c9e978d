#include "nav/planning/lane_keeping.h"

#include <gtest/gtest.h>

#include "tests/nav/planning/ascii_map.h"

namespace autochair::nav::planning {
namespace {

using testing::DefaultFootprint;
using testing::DefaultProfile;
using testing::InflatedAscii;

// A 2.4 m wide corridor, 10 m long (0.2 m per character), walls above and below.
std::vector<std::string> Corridor() {
  std::vector<std::string> rows(14, "#" + std::string(50, ' ') + "#");
  rows.front() = rows.back() = std::string(52, '#');
  return rows;
}

// Poses every 5 cm along y = y0 from x0 to x1, heading +x (or -x when x1 < x0).
std::vector<Pose2> Line(double x0, double x1, double y0) {
  std::vector<Pose2> path;
  const double dir = x1 > x0 ? 1.0 : -1.0;
  for (double x = x0; dir * (x1 - x) >= -1e-9; x += 0.05 * dir) {
    path.emplace_back(x, y0, dir > 0 ? 0.0 : M_PI);
  }
  return path;
}

TEST(LaneKeepingTest, ShiftsToTheRightOfTheCorridorAndKeepsTheEnds) {
  const auto map = InflatedAscii(Corridor(), 0.2);
  const auto path = Line(1.0, 9.0, 1.4);  // the corridor's middle (y from 0.2 to 2.6)
  const auto out = KeepToSide(path, map, DefaultFootprint(), DefaultProfile(), LaneOptions{});
  ASSERT_EQ(out.size(), path.size());
  EXPECT_EQ(out.front(), path.front());
  EXPECT_EQ(out.back(), path.back());
  // Heading +x, right is -y: the middle of the path runs the full offset lower.
  EXPECT_NEAR(out[out.size() / 2].y(), 1.4 - LaneOptions{}.offset_m, 1e-6);
  for (const Pose2& p : out)
    EXPECT_FALSE(costmap::FootprintInCollision(map, p, DefaultFootprint()));
  // Going the other way, right is +y.
  const auto back = KeepToSide(Line(9.0, 1.0, 1.4), map, DefaultFootprint(), DefaultProfile(), {});
  EXPECT_GT(back[back.size() / 2].y(), 1.4 + 0.3);
}

TEST(LaneKeepingTest, KeepsClearOfTheWallsInANarrowCorridor) {
  LaneOptions options;
  options.offset_m = 1.0;  // more than the room there is
  const auto map = InflatedAscii(Corridor(), 0.2);
  const auto out =
      KeepToSide(Line(1.0, 9.0, 1.4), map, DefaultFootprint(), DefaultProfile(), options);
  const costmap::Cost allowed = DefaultProfile().CostAtDistance(options.min_clearance_m);
  for (const Pose2& p : out) {
    EXPECT_LE(costmap::FootprintCost(map, p, DefaultFootprint(), costmap::kLethalCost), allowed)
        << p;
  }
  // The wall is at y = 0.2: the chair's right side stays min_clearance_m from it (5 cm cells).
  EXPECT_GE(out[out.size() / 2].y() - 0.33 - 0.2, options.min_clearance_m - 0.08);
}

TEST(LaneKeepingTest, NoneAndShortPathsAreUnchanged) {
  const auto map = InflatedAscii(Corridor(), 0.2);
  const auto path = Line(1.0, 9.0, 1.4);
  LaneOptions none;
  none.side = "none";
  EXPECT_EQ(KeepToSide(path, map, DefaultFootprint(), DefaultProfile(), none), path);
  const std::vector<Pose2> two = {Pose2(1, 1.4, 0), Pose2(1.05, 1.4, 0)};
  EXPECT_EQ(KeepToSide(two, map, DefaultFootprint(), DefaultProfile(), {}), two);
}

}  // namespace
}  // namespace autochair::nav::planning
