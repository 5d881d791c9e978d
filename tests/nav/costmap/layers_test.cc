#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/costmap/costmap_stack.h"
#include "nav/costmap/layered_costmap.h"
#include "nav/costmap/obstacle_layer.h"
#include "nav/costmap/raytrace.h"
#include "nav/costmap/static_layer.h"
#include "nav/costmap/voxel_layer.h"
#include "nav/costmap/zone_layer.h"
#include "tests/nav/costmap/ascii_grid.h"

namespace autochair::nav::costmap {
namespace {

using test::AsciiGrid;
using test::ToAscii;

// A 4 m x 4 m master at 5 cm with the lower-left corner at (-2, -2), holding one obstacle layer
// that marks at the first sight (confirmation has its own tests).
struct ObstacleFixture {
  LayeredCostmap layered{kNoInformation};
  ObstacleLayer* layer = nullptr;
  explicit ObstacleFixture(int confirm = 1, bool mark_scan_hits = true) {
    layered.Resize({-2, -2}, 0.05, 80, 80);
    ObstacleLayerOptions options;
    options.confirm_observations = confirm;
    options.mark_scan_hits = mark_scan_hits;
    layer = &layered.AddLayer(std::make_unique<ObstacleLayer>(options));
  }
  Cost At(double x, double y) const {
    return layered.costmap().at(*layered.costmap().WorldToCell({x, y}));
  }
};

// A frame at time t (s) marking `points`, with `scan` for clearing.
ObstacleObservation Frame(double t, std::vector<Eigen::Vector2d> points, ClearingScan scan = {}) {
  ObstacleObservation o;
  o.stamp = TimeFromSeconds(t);
  o.points = std::move(points);
  o.scan = std::move(scan);
  return o;
}

// A scan from the origin with `bins` bins over ±35° around +x, all with range `r`.
ClearingScan Scan(int bins, float r) {
  ClearingScan scan;
  scan.angle_min = -35.0 * std::numbers::pi / 180;
  scan.angle_increment = 70.0 * std::numbers::pi / 180 / (bins - 1);
  scan.range_max = 1.8;
  scan.ranges.assign(static_cast<std::size_t>(bins), r);
  return scan;
}

TEST(RaytraceTest, LineVisitsEveryCellOnceInOrder) {
  std::vector<CellIndex> cells;
  ForEachCellOnLine({0, 0}, {5, 2}, [&](CellIndex c) {
    cells.push_back(c);
    return true;
  });
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells.front(), (CellIndex{0, 0}));
  EXPECT_EQ(cells.back(), (CellIndex{5, 2}));
  for (std::size_t i = 1; i < cells.size(); ++i) {
    EXPECT_LE(std::abs(cells[i].x - cells[i - 1].x), 1);
    EXPECT_LE(std::abs(cells[i].y - cells[i - 1].y), 1);
  }
}

TEST(RaytraceTest, ClipSegmentToBox) {
  const auto c = ClipSegment({-1, 0.5}, {3, 0.5}, {0, 0}, {1, 1});
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->first.x(), 0.0, 1e-12);
  EXPECT_NEAR(c->second.x(), 1.0, 1e-12);
  EXPECT_FALSE(ClipSegment({-1, 2}, {3, 2}, {0, 0}, {1, 1}).has_value());
}

TEST(ObstacleLayerTest, MarksThenClearsWhenAScanSeesThrough) {
  ObstacleFixture f;
  // The hit at 1 m straight ahead.
  f.layer->AddObservation(Frame(1.0, {{1.0, 0.0}}, Scan(71, 1.0f)));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.0, 0.0), kLethalCost);
  EXPECT_EQ(f.At(0.5, 0.0), kFreeCost);  // seen free: the unknown master cell becomes free
  EXPECT_EQ(f.layer->grid().at(*f.layer->grid().WorldToCell({0.5, 0.0})), kFreeCost);
  EXPECT_EQ(f.layer->grid().at(*f.layer->grid().WorldToCell({-1.0, 0.0})), kNoInformation);
  // The obstacle moved away: the next scan sees through to its range_max.
  f.layer->AddObservation(Frame(1.1, {}, Scan(71, ClearingScan::kClear)));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.0, 0.0), kFreeCost) << ToAscii(f.layered.costmap());
  EXPECT_EQ(f.At(1.75, 0.0), kFreeCost);  // cleared out to range_max = 1.8 m
}

TEST(ObstacleLayerTest, NanBinsDoNotClear) {
  ObstacleFixture f;
  f.layer->AddObservation(Frame(1.0, {{1.0, 0.0}}));
  f.layered.UpdateMap(Pose2());
  ASSERT_EQ(f.At(1.0, 0.0), kLethalCost);
  f.layer->AddObservation(Frame(1.1, {}, Scan(71, ClearingScan::kUnknown)));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.0, 0.0), kLethalCost);
  EXPECT_EQ(f.At(0.5, 0.0), kNoInformation);  // nothing was seen free either
}

TEST(ObstacleLayerTest, HitCellIsNotClearedByItsOwnRay) {
  ObstacleFixture f;
  const ObstacleObservation o = Frame(1.0, {}, Scan(71, 1.2f));  // hits only: an arc at 1.2 m
  f.layer->AddObservation(o);
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.2, 0.0), kLethalCost);
  f.layer->AddObservation(o);  // the same scan again does not clear its own hits
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.2, 0.0), kLethalCost);
  EXPECT_EQ(f.layer->grid().at(*f.layer->grid().WorldToCell({1.0, 0.0})), kFreeCost);
}

TEST(ObstacleLayerTest, MarkingStopsAtTheMaximumRange) {
  ObstacleLayerOptions options;
  options.obstacle_max_range = 1.0;
  options.confirm_observations = 1;
  LayeredCostmap layered;
  layered.Resize({-2, -2}, 0.05, 80, 80);
  ObstacleLayer& layer = layered.AddLayer(std::make_unique<ObstacleLayer>(options));
  layer.AddObservation(Frame(1.0, {{0.9, 0.0}, {1.5, 0.0}}));
  layered.UpdateMap(Pose2());
  EXPECT_EQ(layer.grid().at(*layer.grid().WorldToCell({0.9, 0.0})), kLethalCost);
  EXPECT_EQ(layer.grid().at(*layer.grid().WorldToCell({1.5, 0.0})), kNoInformation);
}

TEST(ObstacleLayerTest, MarksInViewNotRenewedAreForgottenAfterThePersistence) {
  ObstacleFixture f(1, /*mark_scan_hits=*/false);  // default persistence 2.5 s
  // The camera at the origin looks along +x; every bin returns at 1 m (the marks' distance), so
  // it looks at both marks without its rays clearing them.
  const ClearingScan looking = Scan(71, 1.0f);
  const Eigen::Vector2d ahead(1.0, 0.0), aside(std::cos(0.5), std::sin(0.5));
  f.layer->AddObservation(Frame(1.0, {ahead, aside}, looking));
  f.layered.UpdateMap(Pose2());
  ASSERT_EQ(f.At(1.0, 0.0), kLethalCost);
  // `aside` is seen again at 3 s, `ahead` never: at 4 s only the renewed mark remains.
  f.layer->AddObservation(Frame(3.0, {aside}, looking));
  f.layer->AddObservation(Frame(4.0, {}, looking));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(ahead.x(), ahead.y()), kNoInformation);
  EXPECT_EQ(f.At(aside.x(), aside.y()), kLethalCost);
  f.layer->AddObservation(Frame(5.6, {}, looking));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(aside.x(), aside.y()), kNoInformation);
}

TEST(ObstacleLayerTest, MarksOutOfViewAreKeptUntilTheCameraLooksAgain) {
  ObstacleFixture f(1, /*mark_scan_hits=*/false);
  const Eigen::Vector2d behind(-1.0, 0.2), hidden(1.5, 0.0), blank(std::cos(0.3), std::sin(0.3));
  f.layer->AddObservation(Frame(1.0, {behind, hidden, blank}));
  // Then, for a minute: the fan looks along +x but nothing behind; its bin towards `hidden`
  // returns at 1 m (something nearer hides it), and the bin towards `blank` returns nothing.
  // Bins are 1 deg apart (0.3 rad is bin 35 + 17); neighbouring rays would cross the same cells.
  ClearingScan scan = Scan(71, 1.8f);
  for (int i = -2; i <= 2; ++i) {
    scan.ranges[static_cast<std::size_t>(35 + i)] = 1.0f;
    scan.ranges[static_cast<std::size_t>(35 + 17 + i)] = ClearingScan::kUnknown;
  }
  for (double t = 2.0; t <= 60.0; t += 1.0) f.layer->AddObservation(Frame(t, {}, scan));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(behind.x(), behind.y()), kLethalCost);
  EXPECT_EQ(f.At(hidden.x(), hidden.y()), kLethalCost);
  EXPECT_EQ(f.At(blank.x(), blank.y()), kLethalCost);
  // Turned round, the camera sees nothing where `behind` was (its bin returns beyond it, at
  // 1.8 m, so the ray clears it at once).
  ClearingScan turned = Scan(71, 1.8f);
  turned.angle_min += std::numbers::pi;
  f.layer->AddObservation(Frame(61.0, {}, turned));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(behind.x(), behind.y()), kFreeCost);
}

TEST(ObstacleLayerTest, ADiscAPersonLeftIsFreedOutOfView) {
  ObstacleFixture f(1, /*mark_scan_hits=*/false);
  // A person seen beside the chair, then out of view (behind it): no ray will clear them.
  const Eigen::Vector2d person(-1.0, 0.3), wall(-1.0, -0.5);
  f.layer->AddObservation(Frame(1.0, {person, person + Eigen::Vector2d(0.1, 0), wall}));
  f.layered.UpdateMap(Pose2());
  ASSERT_EQ(f.At(person.x(), person.y()), kLethalCost);
  // The tracker says they walked on from there; the wall nearby stays.
  ObstacleObservation o = Frame(2.0, {}, Scan(71, 1.8f));
  o.vacated.push_back({person, 0.3});
  f.layer->AddObservation(o);
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(person.x(), person.y()), kFreeCost);
  EXPECT_EQ(f.At(person.x() + 0.1, person.y()), kFreeCost);
  EXPECT_EQ(f.At(wall.x(), wall.y()), kLethalCost);
  // A later sighting there marks it again.
  f.layer->AddObservation(Frame(3.0, {person}));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(person.x(), person.y()), kLethalCost);
}

TEST(ObstacleLayerTest, ACellIsAnObstacleOnceTwoFramesInARowSawIt) {
  ObstacleFixture f(/*confirm=*/2);
  f.layer->AddObservation(Frame(1.0, {{1.0, 0.0}, {0.0, 1.0}}));
  f.layered.UpdateMap(Pose2());
  EXPECT_NE(f.At(1.0, 0.0), kLethalCost);  // one sighting: maybe a flying pixel
  // The next frame sees (1, 0) again, not (0, 1); a frame 1 s later sees (0, 1): too late to
  // confirm the first sighting.
  f.layer->AddObservation(Frame(1.1, {{1.0, 0.0}}));
  f.layer->AddObservation(Frame(2.1, {{0.0, 1.0}}));
  f.layered.UpdateMap(Pose2());
  EXPECT_EQ(f.At(1.0, 0.0), kLethalCost);
  EXPECT_NE(f.At(0.0, 1.0), kLethalCost);
  // The same point twice in one frame counts once.
  f.layer->AddObservation(Frame(2.2, {{-1.0, 0.0}, {-1.0, 0.0}}));
  f.layered.UpdateMap(Pose2());
  EXPECT_NE(f.At(-1.0, 0.0), kLethalCost);
}

TEST(ObstacleLayerTest, ZeroPersistenceKeepsMarksUntilCleared) {
  ObstacleLayerOptions options;
  options.mark_persistence_s = 0;
  options.confirm_observations = 1;
  LayeredCostmap layered;
  layered.Resize({-2, -2}, 0.05, 80, 80);
  ObstacleLayer& layer = layered.AddLayer(std::make_unique<ObstacleLayer>(options));
  layer.AddObservation(Frame(1.0, {{1.0, 0.0}}));
  layer.AddObservation(Frame(100.0, {}));
  layered.UpdateMap(Pose2());
  EXPECT_EQ(layer.grid().at(*layer.grid().WorldToCell({1.0, 0.0})), kLethalCost);
}

TEST(ObstacleLayerTest, StaleObservationsMakeTheCostmapNotCurrent) {
  ObstacleFixture f;
  EXPECT_FALSE(f.layered.IsCurrent(TimeFromSeconds(1.0)));  // no data yet
  f.layer->AddObservation(Frame(1.0, {}));
  EXPECT_TRUE(f.layered.IsCurrent(TimeFromSeconds(1.4)));
  EXPECT_FALSE(f.layered.IsCurrent(TimeFromSeconds(1.6)));  // older than 0.5 s
  ASSERT_EQ(f.layered.StaleLayers(TimeFromSeconds(1.6)).size(), 1u);
  EXPECT_EQ(f.layered.StaleLayers(TimeFromSeconds(1.6))[0], "obstacle");
}

TEST(VoxelLayerTest, EachUpdateReplacesTheCells) {
  LayeredCostmap layered(kFreeCost);
  layered.Resize({0, 0}, 0.1, 20, 20);
  VoxelLayer& voxels = layered.AddLayer(std::make_unique<VoxelLayer>());
  voxels.SetObstacles({TimeFromSeconds(2.0), {{0.55, 0.55}, {1.05, 1.05}, {50, 50}}});
  layered.UpdateMap(Pose2());
  EXPECT_EQ(layered.costmap().at({5, 5}), kLethalCost);
  EXPECT_EQ(layered.costmap().at({10, 10}), kLethalCost);
  voxels.SetObstacles({TimeFromSeconds(2.5), {{0.55, 0.55}}});
  const CellWindow changed = layered.UpdateMap(Pose2());
  EXPECT_EQ(layered.costmap().at({5, 5}), kLethalCost);
  EXPECT_EQ(layered.costmap().at({10, 10}), kFreeCost);
  EXPECT_EQ(changed, (CellWindow{5, 5, 11, 11}));  // only the old and new cells' box
  EXPECT_TRUE(layered.IsCurrent(TimeFromSeconds(3.0)));
  EXPECT_FALSE(layered.IsCurrent(TimeFromSeconds(3.6)));
}

TEST(StaticLayerTest, NewMapVersionReplacesTheOld) {
  const Grid first = AsciiGrid(
      "#...\n"
      "....\n",
      0.5);
  const Grid second = AsciiGrid(
      "...#\n"
      "....\n",
      0.5);
  LayeredCostmap layered;
  layered.Resize({0, 0}, 0.5, 4, 2);
  StaticLayer& layer = layered.AddLayer(std::make_unique<StaticLayer>());
  EXPECT_FALSE(layered.IsCurrent(Time{}));
  layer.SetMap(first, 1);
  layered.UpdateMap(Pose2());
  EXPECT_TRUE(layered.IsCurrent(Time{}));
  EXPECT_EQ(layered.costmap().at({0, 1}), kLethalCost);
  layer.SetMap(second, 1);  // same version: ignored
  EXPECT_TRUE(layered.UpdateMap(Pose2()).empty());
  EXPECT_EQ(layered.costmap().at({0, 1}), kLethalCost);
  layer.SetMap(second, 2);
  layered.UpdateMap(Pose2());
  EXPECT_EQ(layered.costmap().at({0, 1}), kFreeCost);
  EXPECT_EQ(layered.costmap().at({3, 1}), kLethalCost);
}

TEST(ZoneLayerTest, KeepOutPolygonIsLethalAndSlowZoneCapsSpeed) {
  LayeredCostmap layered(kFreeCost);
  layered.Resize({0, 0}, 0.05, 100, 100);
  ZoneLayer& zones = layered.AddLayer(std::make_unique<ZoneLayer>());
  Zone keep_out{
      Zone::Kind::kKeepOut, {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}}, 0, "stairs"};
  Zone slow{Zone::Kind::kSlow, {{3.0, 3.0}, {4.5, 3.0}, {3.0, 4.5}}, 0.4, "kitchen"};
  // A keep-out thinner than a cell still blocks: the cells its edges cross.
  Zone sliver{Zone::Kind::kKeepOut, {{0.2, 4.0}, {2.8, 4.0}, {2.8, 4.01}, {0.2, 4.01}}, 0, "rope"};
  zones.SetZones({keep_out, slow, sliver});
  layered.UpdateMap(Pose2());
  const Costmap& map = layered.costmap();
  const auto at = [&](double x, double y) { return map.at(*map.WorldToCell({x, y})); };
  EXPECT_EQ(at(1.5, 1.5), kLethalCost);
  EXPECT_EQ(at(1.02, 1.98), kLethalCost);
  EXPECT_EQ(at(0.9, 1.5), kFreeCost);
  EXPECT_EQ(at(2.1, 1.5), kFreeCost);
  EXPECT_EQ(at(1.5, 4.005), kLethalCost);
  EXPECT_EQ(at(1.5, 4.1), kFreeCost);
  // Slow zone: graded cost, 100 * (1 - 0.4 / 1.6) = 75.
  EXPECT_EQ(at(3.3, 3.3), 75);
  EXPECT_EQ(at(4.2, 4.2), kFreeCost);  // beyond the hypotenuse
  EXPECT_DOUBLE_EQ(*zones.SpeedLimitAt({3.3, 3.3}), 0.4);
  EXPECT_DOUBLE_EQ(*zones.SpeedLimitAt({1.5, 1.5}), 0.0);
  EXPECT_FALSE(zones.SpeedLimitAt({0.5, 0.5}).has_value());
  EXPECT_TRUE(layered.IsCurrent(TimeFromSeconds(100)));  // map data never goes stale
  // Removing the zones frees their cells.
  zones.SetZones({});
  layered.UpdateMap(Pose2());
  EXPECT_EQ(at(1.5, 1.5), kFreeCost);
  EXPECT_EQ(at(3.3, 3.3), kFreeCost);
}

TEST(ZoneLayerTest, OverlappingSlowZonesTakeTheLowerCap) {
  ZoneLayer zones;
  zones.SetZones({{Zone::Kind::kSlow, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}, 0.8, "hall"},
                  {Zone::Kind::kSlow, {{1, 1}, {3, 1}, {3, 3}, {1, 3}}, 0.3, "door"}});
  EXPECT_DOUBLE_EQ(*zones.SpeedLimitAt({0.5, 0.5}), 0.8);
  EXPECT_DOUBLE_EQ(*zones.SpeedLimitAt({1.5, 1.5}), 0.3);
  EXPECT_GT(zones.SlowZoneCost(0.3), zones.SlowZoneCost(0.8));
}

TEST(LayeredCostmapTest, RollingWindowKeepsCellsWhenMoving) {
  ObstacleFixture f;
  f.layer->AddObservation(Frame(1.0, {{1.0, 0.5}}));
  f.layered.UpdateMap(Pose2());
  ASSERT_EQ(f.At(1.0, 0.5), kLethalCost);
  // Move the window 0.5 m along x and 0.25 m along y: the obstacle stays at its map position.
  f.layered.MoveOrigin({-1.5, -1.75});
  EXPECT_NEAR(f.layered.costmap().origin().x(), -1.5, 1e-12);
  f.layered.UpdateMap(Pose2(0.5, 0.25, 0));
  EXPECT_EQ(f.At(1.0, 0.5), kLethalCost);
  EXPECT_EQ(f.layer->grid().origin(), f.layered.costmap().origin());
  // Cells that entered the window are unknown; moving it away and back loses the obstacle.
  EXPECT_EQ(f.At(2.4, 0.0), kNoInformation);
  f.layered.MoveOrigin({2.0, -1.75});
  f.layered.MoveOrigin({-1.5, -1.75});
  f.layered.UpdateMap(Pose2(0.5, 0.25, 0));
  EXPECT_EQ(f.At(1.0, 0.5), kNoInformation);
}

}  // namespace
}  // namespace autochair::nav::costmap
