#include "nav/costmap/costmap_stack.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "tests/nav/costmap/ascii_grid.h"

namespace autochair::nav::costmap {
namespace {

using test::ToAscii;

// A 6 m x 5 m room at 5 cm: walls around, unknown outside, a pillar.
Grid Room() {
  Grid grid({-1.0, -1.0}, 0.05, 120, 100, kCellFree);
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (x == 0 || y == 0 || x == grid.width() - 1 || y == grid.height() - 1) {
        grid.at({x, y}) = kCellOccupied;
      }
      if (x >= 60 && x < 64 && y >= 40 && y < 44) grid.at({x, y}) = kCellOccupied;
    }
  }
  grid.at({5, 5}) = kCellUnknown;
  return grid;
}

ObstacleObservation Observation(double t, std::vector<Eigen::Vector2d> points) {
  ObstacleObservation o;
  o.stamp = TimeFromSeconds(t);
  o.points = std::move(points);
  return o;
}

TEST(CostmapStackTest, GlobalCostmapTakesTheMapsGeometryAndInflatesIt) {
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  CostmapOptions options;  // the map and zones only: no sensor layer to go stale
  options.global.use_obstacle_layer = false;
  options.global.use_voxel_layer = false;
  CostmapStack global = CostmapStack::Global(options, footprint);
  EXPECT_FALSE(global.IsCurrent(Time{}));  // no map yet
  EXPECT_TRUE(global.Update(Pose2()).empty());
  const Grid room = Room();
  global.SetMap(room, 7);
  global.Update(Pose2());
  EXPECT_TRUE(global.IsCurrent(TimeFromSeconds(1e6)));  // map layers never go stale
  ASSERT_EQ(global.costmap().width(), 120);
  EXPECT_EQ(global.costmap().origin(), room.origin());
  EXPECT_EQ(global.costmap(), Inflated(CostmapFromGrid(room), footprint));
  EXPECT_EQ(global.inflation().CostAtDistance(0.2), kInscribedCost);
}

TEST(CostmapStackTest, IncrementalUpdatesEqualAFullRecompute) {
  // The bounds logic: after any sequence of small changes the master equals inflating the
  // layers' combination from scratch.
  CostmapOptions options;
  options.global.use_obstacle_layer = true;
  options.obstacle_layer.max_age_s = 0;
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  CostmapStack global = CostmapStack::Global(options, footprint);
  const Grid room = Room();
  global.SetMap(room, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-0.9, 4.9), uy(-0.9, 3.9), ua(-3.1, 3.1);
  for (int step = 0; step < 12; ++step) {
    ObstacleObservation o = Observation(step, {});
    o.origin = {ux(rng), uy(rng)};
    for (int i = 0; i < 5; ++i) o.points.push_back({ux(rng), uy(rng)});
    o.scan.angle_min = ua(rng);
    o.scan.angle_increment = 0.02;
    o.scan.range_max = 3.0;
    o.scan.ranges.assign(40, step % 2 ? ClearingScan::kClear : 1.5f);
    global.AddObservation(o);
    global.Update(Pose2());
    Costmap combined = CostmapFromGrid(room);
    const Costmap& obstacles = global.obstacle_layer()->grid();
    for (std::size_t i = 0; i < combined.costs().size(); ++i) {
      combined.costs()[i] = CombineMax(combined.costs()[i], obstacles.costs()[i]);
    }
    ASSERT_EQ(global.costmap(), Inflated(combined, footprint)) << "step " << step;
  }
}

TEST(CostmapStackTest, LocalCostmapRollsWithTheChair) {
  CostmapOptions options;
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  CostmapStack local = CostmapStack::Local(options, footprint);
  ASSERT_EQ(local.costmap().width(), 80);  // 4 m at 5 cm
  ASSERT_EQ(local.costmap().height(), 80);
  local.SetMap(Room(), 1);
  local.AddObservation(Observation(1.0, {{2.01, 1.01}}));
  local.SetProjectedObstacles({TimeFromSeconds(1.0), {{2.01, 2.01}}});
  local.Update(Pose2(1.0, 1.0, 0.3));
  const Costmap& map = local.costmap();
  // Centred on the chair, on whole cells.
  EXPECT_NEAR(map.origin().x(), -1.0, 1e-9);
  EXPECT_NEAR(map.origin().y(), -1.0, 1e-9);
  const auto at = [&](double x, double y) { return map.at(*map.WorldToCell({x, y})); };
  EXPECT_EQ(at(2.01, 1.01), kLethalCost);       // obstacle layer
  EXPECT_EQ(at(2.01, 2.01), kLethalCost);       // voxel layer
  EXPECT_EQ(at(2.025, 1.225), kInscribedCost);  // inflated
  EXPECT_EQ(at(-0.975, 1.0), kLethalCost);      // the static map's west wall
  EXPECT_TRUE(local.IsCurrent(TimeFromSeconds(1.2)));
  // Drive 0.83 m: the window follows, the obstacle stays put.
  local.AddObservation(Observation(1.3, {}));
  local.SetProjectedObstacles({TimeFromSeconds(1.3), {{2.01, 2.01}}});
  local.Update(Pose2(1.83, 1.0, 0.0));
  EXPECT_NEAR(local.costmap().origin().x(), -0.15, 1e-9);
  EXPECT_EQ(at(2.01, 1.01), kLethalCost) << ToAscii(local.costmap());
  EXPECT_EQ(at(2.01, 2.01), kLethalCost);
  // The obstacle layer goes stale without new frames.
  EXPECT_FALSE(local.IsCurrent(TimeFromSeconds(2.0)));
  EXPECT_EQ(local.StaleLayers(TimeFromSeconds(2.0)), (std::vector<std::string>{"obstacle"}));
}

TEST(CostmapStackTest, ConfigurableWindowAndLayers) {
  CostmapOptions options;
  options.local.width = 6.0;
  options.local.height = 3.0;
  options.local.resolution = 0.1;
  options.local.use_static_layer = false;
  options.local.use_voxel_layer = false;
  CostmapStack local = CostmapStack::Local(options, Footprint::FromChair(ChairModel{}));
  EXPECT_EQ(local.costmap().width(), 60);
  EXPECT_EQ(local.costmap().height(), 30);
  EXPECT_EQ(local.static_layer(), nullptr);
  EXPECT_EQ(local.voxel_layer(), nullptr);
  ASSERT_NE(local.obstacle_layer(), nullptr);
  local.SetMap(Room(), 1);  // no static layer: ignored
  local.SetProjectedObstacles({});
  local.AddObservation(Observation(5.0, {}));
  local.Update(Pose2());
  EXPECT_EQ(local.costmap().at({30, 15}), kNoInformation);  // never seen
  EXPECT_TRUE(local.IsCurrent(TimeFromSeconds(5.1)));
}

TEST(CostmapStackTest, ZonesReachBothCostmapsAndTheSpeedLimit) {
  CostmapStack global = CostmapStack::Global(CostmapOptions{}, Footprint::FromChair(ChairModel{}));
  global.SetMap(Room(), 1);
  global.SetZones({{Zone::Kind::kKeepOut, {{2, 2}, {3, 2}, {3, 3}, {2, 3}}, 0, "stairs"},
                   {Zone::Kind::kSlow, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.5, "door"}});
  global.Update(Pose2());
  const Costmap& map = global.costmap();
  EXPECT_EQ(map.at(*map.WorldToCell({2.5, 2.5})), kLethalCost);
  EXPECT_EQ(map.at(*map.WorldToCell({1.9, 2.5})), kInscribedCost);  // keep-out is inflated too
  EXPECT_GT(map.at(*map.WorldToCell({0.5, 0.5})), kFreeCost);
  EXPECT_DOUBLE_EQ(*global.SpeedLimitAt({0.5, 0.5}), 0.5);
}

TEST(CostmapStackTest, OptionsValidate) {
  CostmapOptions options;
  EXPECT_TRUE(options.Validate().ok());
  options.obstacle_layer.raytrace_max_range = 1.0;
  EXPECT_FALSE(options.Validate().ok());
}

}  // namespace
}  // namespace autochair::nav::costmap
