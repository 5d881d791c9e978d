#include "hw/sim/world_map.h"

#include <gtest/gtest.h>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/collision.h"
#include "hw/sim/scene.h"

namespace autochair::hw::sim {
namespace {

std::int8_t At(const nav::Grid& grid, double x, double y) {
  return grid.ValueOr(grid.WorldToCellUnchecked({x, y}), -2);
}

World RoomWorld() {
  World w;
  w.walls.push_back({{0, 0}, {4, 0}, 0.1, 0.0, 2.4, Material::kPaint});
  Box table;
  table.center = {2, 2};
  table.size = {1.0, 0.6};
  table.z_bottom = 0.7;
  table.z_top = 0.75;
  table.name = "table";
  w.boxes.push_back(table);
  Box shelf = table;  // above the chair and rider: not an obstacle
  shelf.center = {3.5, 2};
  shelf.z_bottom = 1.6;
  shelf.z_top = 1.7;
  w.boxes.push_back(shelf);
  w.cylinders.push_back({{1, 3}, 0.2, 0.0, 1.0, Material::kMetal, "bin"});
  w.floor.holes.push_back({{{0.5, 1.0}, {1.0, 1.0}, {1.0, 1.5}, {0.5, 1.5}}, 0.2});
  return w;
}

TEST(WorldMapTest, SolidsInTheChairsHeightBandAndHolesAreOccupied) {
  const nav::Grid grid = WorldOccupancyGrid(RoomWorld(), nav::ChairModel{});
  EXPECT_EQ(At(grid, 2.0, 0.0), nav::kCellOccupied);    // wall
  EXPECT_EQ(At(grid, 2.0, 0.1), nav::kCellFree);        // 5 cm beside the 10 cm wall
  EXPECT_EQ(At(grid, 2.4, 2.2), nav::kCellOccupied);    // table top overhang
  EXPECT_EQ(At(grid, 3.5, 2.0), nav::kCellFree);        // shelf above the chair
  EXPECT_EQ(At(grid, 1.0, 3.15), nav::kCellOccupied);   // cylinder
  EXPECT_EQ(At(grid, 1.0, 3.25), nav::kCellFree);       // just outside its 0.2 m radius
  EXPECT_EQ(At(grid, 0.75, 1.25), nav::kCellOccupied);  // floor hole
  EXPECT_EQ(At(grid, 2.0, 1.0), nav::kCellFree);
}

TEST(WorldMapTest, CoversTheWorldWithAMargin) {
  const nav::Grid grid = WorldOccupancyGrid(RoomWorld(), nav::ChairModel{}, 0.05, 1.0);
  EXPECT_LE(grid.origin().x(), -1.0);
  EXPECT_GE(grid.origin().x() + grid.width_m(), 5.0);
  EXPECT_EQ(grid.resolution(), 0.05);
}

TEST(WorldMapTest, BundledWorldsStartsAreFreeAndWallsOccupied) {
  for (const std::string name : {"office", "apartment", "doors"}) {
    auto world = LoadBundledWorld(name);
    ASSERT_TRUE(world.ok()) << world.status().ToString();
    const nav::Grid grid = WorldOccupancyGrid(*world, nav::ChairModel{});
    for (const NamedPose& s : world->starts) {
      EXPECT_EQ(At(grid, s.pose.x(), s.pose.y()), nav::kCellFree) << name << " " << s.name;
    }
    ASSERT_FALSE(world->walls.empty());
    const Wall& wall = world->walls.front();
    const Eigen::Vector2d mid = 0.5 * (wall.from + wall.to);
    EXPECT_EQ(At(grid, mid.x(), mid.y()), nav::kCellOccupied) << name;
  }
}

}  // namespace
}  // namespace autochair::hw::sim
