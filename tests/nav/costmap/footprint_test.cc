#include "nav/costmap/footprint.h"

#include <gtest/gtest.h>

#include <numbers>

namespace autochair::nav::costmap {
namespace {

// A 4 m x 4 m free map at 5 cm with the lower-left corner at (-2, -2).
Costmap FreeMap() { return Costmap({-2.0, -2.0}, 0.05, 80, 80, kFreeCost); }

TEST(FootprintTest, RadiiOfTheDefaultChair) {
  const Footprint f = Footprint::FromChair(ChairModel{});
  EXPECT_NEAR(f.InscribedRadius(), 0.33, 1e-9);
  EXPECT_NEAR(f.CircumscribedRadius(), std::hypot(0.535, 0.33), 1e-9);
}

TEST(FootprintTest, RearWheelDriveShiftsTheRectangleAhead) {
  ChairModel chair;
  chair.footprint_center_x = 0.35;
  const Footprint f = Footprint::FromChair(chair);
  EXPECT_NEAR(f.front, 0.885, 1e-9);
  EXPECT_NEAR(f.back, -0.185, 1e-9);
  EXPECT_NEAR(f.InscribedRadius(), 0.185, 1e-9);
  EXPECT_NEAR(f.CircumscribedRadius(), std::hypot(0.885, 0.33), 1e-9);
}

TEST(FootprintTest, ObstacleUnderTheRectangleButOutsideTheCircleCollides) {
  Costmap map = FreeMap();
  const Footprint f = Footprint::FromChair(ChairModel{});
  // 0.5 m ahead of the axle: inside the 1.07 m long rectangle, outside the 0.33 m circle.
  map.at(*map.WorldToCell({0.5, 0.0})) = kLethalCost;
  EXPECT_TRUE(FootprintInCollision(map, Pose2(0, 0, 0), f));
  // Turned 90°, the same point is 0.5 m to the chair's right: outside the 0.33 m half width.
  EXPECT_FALSE(FootprintInCollision(map, Pose2(0, 0, std::numbers::pi / 2), f));
}

TEST(FootprintTest, CostIsTheHighestUnderTheFootprint) {
  Costmap map = FreeMap();
  map.at(*map.WorldToCell({0.2, 0.1})) = 100;
  map.at(*map.WorldToCell({0.0, -0.2})) = 40;
  EXPECT_EQ(FootprintCost(map, Pose2(0, 0, 0), Footprint::FromChair(ChairModel{})), 100);
}

TEST(FootprintTest, UnknownAndOffMapCellsCountAsAsked) {
  const Footprint f = Footprint::FromChair(ChairModel{});
  const Costmap map = FreeMap();
  const Pose2 at_edge(1.8, 0.0, 0.0);  // the front sticks out past x = 2
  EXPECT_FALSE(FootprintInCollision(map, at_edge, f));
  EXPECT_TRUE(FootprintInCollision(map, at_edge, f, /*unknown_is_lethal=*/true));
  EXPECT_EQ(FootprintCost(map, at_edge, f), kNoInformation);
}

TEST(FootprintTest, CoversEveryCellTheOutlineCrosses) {
  // Rotated at 30°, every lethal cell whose centre is within half a cell of the rectangle hits.
  const Footprint f = Footprint::FromChair(ChairModel{});
  const Pose2 pose(0.1, -0.2, std::numbers::pi / 6);
  Costmap probe = FreeMap();
  int covered = 0;
  for (int y = 0; y < probe.height(); ++y) {
    for (int x = 0; x < probe.width(); ++x) {
      Costmap map = FreeMap();
      map.at({x, y}) = kLethalCost;
      const Eigen::Vector2d base = pose.inverse() * map.CellCenter({x, y});
      const bool expected = f.Contains(base, map.resolution() / 2);
      ASSERT_EQ(FootprintInCollision(map, pose, f), expected) << x << "," << y;
      covered += expected;
    }
  }
  // About the rectangle's area (plus a half-cell rim) in cells.
  EXPECT_NEAR(covered, (1.07 + 0.05) * (0.66 + 0.05) / 0.0025, 30);
}

TEST(CostmapTest, FromGridMapsOccupancyToCosts) {
  Grid grid({1.0, 2.0}, 0.1, 3, 1, kCellUnknown);
  grid.at({1, 0}) = 0;
  grid.at({2, 0}) = 100;
  const Costmap map = CostmapFromGrid(grid);
  EXPECT_EQ(map.at({0, 0}), kNoInformation);
  EXPECT_EQ(map.at({1, 0}), kFreeCost);
  EXPECT_EQ(map.at({2, 0}), kLethalCost);
  EXPECT_EQ(map.WorldToCell({1.25, 2.05})->x, 2);
  EXPECT_FALSE(map.WorldToCell({0.99, 2.05}).has_value());
}

}  // namespace
}  // namespace autochair::nav::costmap
