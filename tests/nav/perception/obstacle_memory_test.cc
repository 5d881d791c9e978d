#include "nav/perception/obstacle_memory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/nav/perception/reference_test_scene.h"

namespace autochair::nav::perception {
namespace {

using testing::Box;
using testing::Scene;

// Renders the scene from the chair at (x, y, yaw) with the default mount and Kinect v2
// intrinsics, and inserts every 4th pixel (the paper's decimation): points above 5 cm as hits,
// floor points as pass-throughs.
struct Camera {
  CameraIntrinsics intrinsics;
  CameraMount mount;

  testing::SplitCloud Frame(const Scene& scene, double x, double y, double yaw,
                            Eigen::Vector3f* origin) const {
    const Eigen::Isometry3d world_T_camera = testing::ChairPose(x, y, yaw) * mount.base_T_camera();
    *origin = world_T_camera.translation().cast<float>();
    return testing::BackProject(testing::Render(scene, intrinsics, world_T_camera), world_T_camera,
                                4);
  }

  InsertStats Insert(ObstacleMemory& memory, const Scene& scene, double x, double y = 0.0,
                     double yaw = 0.0) const {
    Eigen::Vector3f origin;
    const testing::SplitCloud cloud = Frame(scene, x, y, yaw, &origin);
    return memory.Insert(cloud.obstacles, cloud.floor, origin,
                         Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)));
  }
};

// True when one of the cells contains the point (x, y).
bool HasCellAt(const Cells2D& cells, float x, float y) {
  const float h = 0.5f * cells.cell_size + 1e-4f;
  return std::any_of(cells.centres.begin(), cells.centres.end(), [&](const Eigen::Vector2f& c) {
    return std::abs(c.x() - x) <= h && std::abs(c.y() - y) <= h;
  });
}

// Cells whose centres fall in [x0, x1] x [y0, y1].
int CountCellsIn(const Cells2D& cells, float x0, float x1, float y0, float y1) {
  return static_cast<int>(
      std::count_if(cells.centres.begin(), cells.centres.end(), [&](const Eigen::Vector2f& c) {
        return c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1;
      }));
}

// Off the voxel grid (5 cm), so that its front face does not straddle two voxel columns.
const Box kBox{{2.02, -0.18, 0.0}, {2.32, 0.18, 0.5}};

TEST(ObstacleMemoryTest, OptionsValidate) {
  EXPECT_TRUE(ObstacleMemoryOptions{}.Validate().ok());
  ObstacleMemoryOptions o;
  o.z_min = 2.0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.clamping_max = 0.45;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.resolution = 0.01;
  o.window_half_size = 20.0;
  EXPECT_FALSE(o.Validate().ok());  // 4001 x 4001 x 150 voxels of scratch
}

TEST(ObstacleMemoryTest, SeenBoxIsOccupiedOnlyWhereItIs) {
  const Camera camera;
  ObstacleMemory memory;
  const InsertStats stats = camera.Insert(memory, Scene{true, {kBox}}, 0.0);
  EXPECT_GT(stats.rays, 1000u);
  EXPECT_GT(stats.hit_voxels, 20u);
  EXPECT_GT(stats.free_voxels, stats.hit_voxels);

  const Cells2D cells = memory.OccupiedCells2D(0.02f, 1.5f);
  EXPECT_FLOAT_EQ(cells.cell_size, 0.05f);
  // The front face (x = 2.02) across the box's width.
  for (float y = -0.175f; y <= 0.175f; y += 0.05f) EXPECT_TRUE(HasCellAt(cells, 2.03f, y)) << y;
  // Nothing but the box: the floor passes through and is never a hit.
  for (const Eigen::Vector2f& c : cells.centres) {
    EXPECT_TRUE(c.x() > 1.95f && c.x() < 2.35f && std::abs(c.y()) < 0.25f)
        << c.transpose() << " is not on the box";
  }
  EXPECT_TRUE(memory.IsOccupied({2.03f, 0.0f, 0.3f}));
  EXPECT_EQ(memory.At({1.5f, 0.0f, 0.3f}), Occupancy::kFree);      // in front, seen through
  EXPECT_EQ(memory.At({2.15f, 0.0f, 0.2f}), Occupancy::kUnknown);  // inside, never seen
}

TEST(ObstacleMemoryTest, RemovedBoxIsClearedByRaysThroughItsPlace) {
  const Camera camera;
  ObstacleMemory memory;
  // Seen for long enough to be clamped at the top probability.
  for (int i = 0; i < 10; ++i) camera.Insert(memory, Scene{true, {kBox}}, 0.0);
  ASSERT_GT(CountCellsIn(memory.OccupiedCells2D(0.02f, 1.5f), 1.9f, 2.4f, -0.3f, 0.3f), 10);

  // The box is gone: rays now reach the floor behind where it stood.
  int frames = 0;
  while (frames < 20 &&
         CountCellsIn(memory.OccupiedCells2D(0.02f, 1.5f), 1.9f, 2.4f, -0.3f, 0.3f) > 0) {
    camera.Insert(memory, Scene{true, {}}, 0.0);
    ++frames;
  }
  std::printf("[ memory ] removed box cleared after %d frames\n", frames);
  EXPECT_GE(frames, 2);  // one contradicting frame does not erase a confident obstacle
  EXPECT_LE(frames, 8);  // 6 with the default probabilities
  EXPECT_EQ(memory.At({2.03f, 0.0f, 0.3f}), Occupancy::kFree);
  EXPECT_TRUE(memory.OccupiedCells2D(0.02f, 1.5f).centres.empty());
}

TEST(ObstacleMemoryTest, TableTopStaysWhileTheFloorUnderItIsSeen) {
  const Camera camera;
  // A top without legs from 1.2 m to 3.6 m ahead, 0.65 - 0.70 m high (one voxel layer thick, so
  // that no voxel is part table, part the free gap below it).
  const Scene scene{true, {Box{{1.2, -0.5, 0.65}, {3.6, 0.5, 0.70}}}};
  ObstacleMemory memory;
  camera.Insert(memory, scene, 0.0);
  const Cells2D first = memory.OccupiedCells2D(0.5f, 1.0f);
  ASSERT_FALSE(first.centres.empty());

  // The camera sees the floor under the top through the gap below its front edge: rays steeper
  // than the edge reach the floor from 1.2 m to 2.26 m.
  Eigen::Vector3f origin;
  const testing::SplitCloud cloud = camera.Frame(scene, 0.0, 0.0, 0.0, &origin);
  const auto under = std::count_if(cloud.floor.begin(), cloud.floor.end(), [](const auto& p) {
    return p.x() > 1.4f && p.x() < 2.1f && std::abs(p.y()) < 0.4f;
  });
  ASSERT_GT(under, 20);

  // Drive towards it and wait: rays under the top keep passing, the top keeps being hit.
  for (int i = 1; i <= 15; ++i) camera.Insert(memory, scene, std::min(0.05 * i, 0.5));
  const Cells2D cells = memory.OccupiedCells2D(0.5f, 1.0f);
  // Everything the first frame saw of the near half is still there (further on, the pixels hit
  // the top at a grazing angle and so sparsely that single voxels come and go).
  for (const Eigen::Vector2f& c : first.centres) {
    if (c.x() > 2.4f) continue;
    EXPECT_TRUE(HasCellAt(cells, c.x(), c.y())) << c.transpose() << " of the top was cleared";
  }
  // The near part of the top, where the pixels are dense, is occupied cell by cell.
  for (float x = 1.225f; x < 2.0f; x += 0.05f) {
    for (float y = -0.475f; y < 0.5f; y += 0.05f) {
      EXPECT_TRUE(HasCellAt(cells, x, y)) << x << " " << y;
    }
  }
  for (const Eigen::Vector2f& c : cells.centres) {
    EXPECT_TRUE(c.x() > 1.15f && c.x() < 3.65f && std::abs(c.y()) < 0.55f) << c.transpose();
  }
  // Under the top: free (the rays passed) and not an obstacle column below 0.6 m.
  EXPECT_EQ(memory.At({1.6f, 0.0f, 0.3f}), Occupancy::kFree);
  EXPECT_EQ(CountCellsIn(memory.OccupiedCells2D(0.02f, 0.6f), 1.0f, 4.0f, -1.0f, 1.0f), 0);
}

TEST(ObstacleMemoryTest, ForgetColumnsFreesOnlyTheDisc) {
  const Camera camera;
  ObstacleMemory memory;
  const Box left{{2.02, 0.52, 0.0}, {2.32, 0.82, 1.2}};
  const Box right{{2.02, -0.82, 0.0}, {2.32, -0.52, 1.2}};
  camera.Insert(memory, Scene{true, {left, right}}, 0.0);
  ASSERT_TRUE(memory.IsOccupied({2.03f, 0.67f, 0.3f}));
  ASSERT_TRUE(memory.IsOccupied({2.03f, -0.67f, 0.3f}));
  // Where a person stood beside the chair and walked off, out of the camera's view: a disc
  // round the left box only.
  EXPECT_GT(memory.ForgetColumns({2.17f, 0.67f}, 0.3f), 10u);
  EXPECT_EQ(memory.At({2.03f, 0.67f, 0.3f}), Occupancy::kFree);
  EXPECT_EQ(memory.At({2.03f, 0.67f, 1.1f}), Occupancy::kFree);  // the whole column
  EXPECT_TRUE(memory.IsOccupied({2.03f, -0.67f, 0.3f}));
  const Cells2D cells = memory.OccupiedCells2D(0.02f, 1.5f);
  EXPECT_EQ(CountCellsIn(cells, 1.9f, 2.4f, 0.45f, 0.9f), 0);
  EXPECT_GT(CountCellsIn(cells, 1.9f, 2.4f, -0.9f, -0.45f), 5);
  // Forgetting is not a ray: seen again, the box is back at once.
  camera.Insert(memory, Scene{true, {left, right}}, 0.0);
  EXPECT_TRUE(memory.IsOccupied({2.03f, 0.67f, 0.3f}));
  // Nothing to forget, bad input: nothing happens.
  EXPECT_EQ(memory.ForgetColumns({-3.0f, 0.0f}, 0.3f), 0u);
  EXPECT_EQ(memory.ForgetColumns({std::nanf(""), 0.0f}, 0.3f), 0u);
  EXPECT_EQ(memory.ForgetColumns({2.17f, -0.67f}, -1.0f), 0u);
  EXPECT_EQ(ObstacleMemory().ForgetColumns({0.0f, 0.0f}, 1.0f), 0u);
}

TEST(ObstacleMemoryTest, IsolatedVoxelsAreFlyingPixelsNotObstacles) {
  ObstacleMemory memory;
  const Eigen::Vector3f origin(0.0f, 0.0f, 1.2f);
  memory.Insert({{2.02f, 0.52f, 0.52f},  // alone: a flying pixel
                 {1.02f, -0.48f, 0.32f},
                 {1.02f, -0.48f, 0.37f},  // a thin leg, two voxels high
                 {1.52f, 0.02f, 0.72f},
                 {1.57f, 0.07f, 0.72f}},  // two voxels of a table edge
                {}, origin, {0.0f, 0.0f});
  ASSERT_TRUE(memory.IsOccupied({2.02f, 0.52f, 0.52f}));  // remembered, just not projected
  const Cells2D cells = memory.OccupiedCells2D(0.02f, 1.5f);
  EXPECT_FALSE(HasCellAt(cells, 2.02f, 0.52f));
  EXPECT_TRUE(HasCellAt(cells, 1.02f, -0.48f));
  EXPECT_TRUE(HasCellAt(cells, 1.52f, 0.02f));
  EXPECT_TRUE(HasCellAt(cells, 1.57f, 0.07f));
  EXPECT_EQ(cells.centres.size(), 3u);
  // Only the leg's upper voxel in the band: still supported by the one below it.
  EXPECT_TRUE(HasCellAt(memory.OccupiedCells2D(0.35f, 0.5f), 1.02f, -0.48f));

  ObstacleMemoryOptions keep;
  keep.drop_isolated_voxels = false;
  ObstacleMemory all(keep);
  all.Insert({{2.02f, 0.52f, 0.52f}}, {}, origin, {0.0f, 0.0f});
  EXPECT_TRUE(HasCellAt(all.OccupiedCells2D(0.02f, 1.5f), 2.02f, 0.52f));
}

TEST(ObstacleMemoryTest, OccupiedCells2DFiltersByHeight) {
  // Single voxels, each alone: projected only with drop_isolated_voxels off.
  ObstacleMemoryOptions options;
  options.drop_isolated_voxels = false;
  ObstacleMemory memory(options);
  const Eigen::Vector3f origin(0.0f, 0.0f, 1.2f);
  std::vector<Eigen::Vector3f> hits = {
      {1.0f, 0.0f, 0.2f},    // low box
      {1.5f, 0.5f, 0.8f},    // table top
      {2.0f, -0.5f, 1.8f},   // above the chair's height: never stored
      {0.0f, 3.0f, 0.01f},   // on the floor: its voxel's centre (0.025 m) is in the band
      {0.0f, -3.0f, -0.2f},  // below the floor: not stored
  };
  memory.Insert(hits, {}, origin, {0.0f, 0.0f});

  const Cells2D low = memory.OccupiedCells2D(0.02f, 0.4f);
  EXPECT_TRUE(HasCellAt(low, 1.0f, 0.0f));
  EXPECT_FALSE(HasCellAt(low, 1.5f, 0.5f));
  EXPECT_TRUE(HasCellAt(low, 0.0f, 3.0f));
  const Cells2D high = memory.OccupiedCells2D(0.5f, 1.0f);
  EXPECT_FALSE(HasCellAt(high, 1.0f, 0.0f));
  EXPECT_TRUE(HasCellAt(high, 1.5f, 0.5f));
  const Cells2D all = memory.OccupiedCells2D(-5.0f, 5.0f);
  EXPECT_EQ(all.centres.size(), 3u);
  EXPECT_FALSE(HasCellAt(all, 2.0f, -0.5f));
  EXPECT_FALSE(HasCellAt(all, 0.0f, -3.0f));
  EXPECT_EQ(memory.At({2.0f, -0.5f, 1.8f}), Occupancy::kUnknown);
  // Its ray still cleared the band on the way up.
  EXPECT_EQ(memory.At({0.66f, -0.165f, 1.398f}), Occupancy::kFree);
  EXPECT_TRUE(memory.OccupiedCells2D(0.9f, 0.3f).centres.empty());  // empty band
}

TEST(ObstacleMemoryTest, RaysAreCutAtMaxRange) {
  ObstacleMemory memory;
  const Eigen::Vector3f origin(0.0f, 0.0f, 1.0f);
  // 6 m away along +y: beyond max_range (4.5 m) and the window (4 m); only clears to 4.5 m.
  memory.Insert({{0.0f, 3.9f, 1.0f}, {0.0f, -6.0f, 1.0f}}, {}, origin, {0.0f, 0.0f});
  EXPECT_TRUE(memory.IsOccupied({0.0f, 3.9f, 1.0f}));
  EXPECT_EQ(memory.At({0.0f, -3.0f, 1.0f}), Occupancy::kFree);
  EXPECT_EQ(memory.At({0.0f, -6.0f, 1.0f}), Occupancy::kUnknown);
  // A hit inside range but outside the window only clears up to the window's edge.
  memory.Insert({{4.3f, 0.0f, 1.0f}}, {}, origin, {0.0f, 0.0f});
  EXPECT_EQ(memory.At({4.3f, 0.0f, 1.0f}), Occupancy::kUnknown);
  EXPECT_EQ(memory.At({3.9f, 0.0f, 1.0f}), Occupancy::kFree);
}

TEST(ObstacleMemoryTest, HitsWinOverPassThroughsOfTheSameFrame) {
  ObstacleMemory memory;
  const Eigen::Vector3f origin(0.0f, 0.0f, 1.0f);
  // The pass-through at 3 m crosses the hit's voxel at 1.5 m.
  memory.Insert({{1.5f, 0.0f, 1.0f}}, {{3.0f, 0.0f, 1.0f}}, origin, {0.0f, 0.0f});
  EXPECT_TRUE(memory.IsOccupied({1.5f, 0.0f, 1.0f}));
  EXPECT_EQ(memory.At({2.5f, 0.0f, 1.0f}), Occupancy::kFree);
  // The pass-through's own voxel is not claimed free: that is where the surface is.
  EXPECT_EQ(memory.At({3.0f, 0.0f, 1.0f}), Occupancy::kUnknown);
}

TEST(ObstacleMemoryTest, RollingWindowForgetsWhatTheChairLeftBehind) {
  const Camera camera;
  ObstacleMemory memory;
  camera.Insert(memory, Scene{true, {kBox}}, 0.0);
  ASSERT_TRUE(memory.IsOccupied({2.03f, 0.0f, 0.3f}));

  std::size_t nodes_at_10m = 0;
  std::size_t deleted = 0;
  std::size_t max_nodes = 0;
  for (double x = 0.5; x <= 40.0; x += 0.5) {
    deleted += camera.Insert(memory, Scene{true, {}}, x).nodes_deleted;
    max_nodes = std::max(max_nodes, memory.NodeCount());
    if (x == 10.0) nodes_at_10m = memory.NodeCount();
    if (x == 10.0) {
      EXPECT_EQ(memory.At({2.03f, 0.0f, 0.3f}), Occupancy::kUnknown);  // 8 m behind: gone
    }
  }
  std::printf("[ memory ] nodes at 10 m: %zu, at 40 m: %zu, max %zu, deleted %zu, %zu bytes\n",
              nodes_at_10m, memory.NodeCount(), max_nodes, deleted, memory.MemoryBytes());
  EXPECT_GT(deleted, 0u);
  // Without the window the tree would grow with the distance driven (4x from 10 m to 40 m).
  EXPECT_LT(max_nodes, nodes_at_10m * 3 / 2);
  EXPECT_EQ(memory.window_centre(), Eigen::Vector2f(40.0f, 0.0f));
  EXPECT_EQ(memory.At({38.0f, 0.0f, 0.5f}), Occupancy::kFree);     // behind, in the window
  EXPECT_EQ(memory.At({35.0f, 0.0f, 0.5f}), Occupancy::kUnknown);  // behind, left the window
  EXPECT_EQ(memory.At({10.0f, 0.0f, 0.5f}), Occupancy::kUnknown);
  EXPECT_TRUE(memory.OccupiedCells2D(0.02f, 1.5f).centres.empty());

  memory.Clear();
  EXPECT_EQ(memory.NodeCount(), 0u);
}

TEST(ObstacleMemoryTest, TurningChairKeepsTheWindowAroundIt) {
  const Camera camera;
  ObstacleMemory memory;
  // Look around on the spot at a box on each side; both stay remembered.
  const Scene scene{
      true, {Box{{1.5, 1.0, 0.0}, {1.8, 1.3, 0.6}}, Box{{-1.8, -1.3, 0.0}, {-1.5, -1.0, 0.6}}}};
  for (int i = 0; i < 16; ++i) camera.Insert(memory, scene, 0.0, 0.0, i * 0.4);
  const Cells2D cells = memory.OccupiedCells2D(0.02f, 1.5f);
  EXPECT_GT(CountCellsIn(cells, 1.4f, 1.9f, 0.9f, 1.4f), 4);
  EXPECT_GT(CountCellsIn(cells, -1.9f, -1.4f, -1.4f, -0.9f), 4);
}

// Timing on full 512 x 424 frames: printed, never asserted (a slow machine must not fail a test).
TEST(ObstacleMemoryTest, PrintsInsertTime) {
  const Camera camera;
  const Scene scene{true,
                    {Box{{4.0, -3.0, 0.0}, {4.2, 3.0, 2.5}},     // wall
                     Box{{2.0, -0.8, 0.0}, {2.4, -0.4, 0.8}},    // box
                     Box{{2.5, 0.3, 0.66}, {3.5, 1.3, 0.70}}}};  // table top
  ObstacleMemory memory;
  std::vector<double> insert_ms;
  std::vector<double> query_ms;
  InsertStats last;
  std::size_t points = 0;
  for (int i = 0; i < 40; ++i) {
    Eigen::Vector3f origin;
    const double x = 0.02 * i;
    const double yaw = 0.01 * i;
    const testing::SplitCloud cloud = camera.Frame(scene, x, 0.0, yaw, &origin);
    points = cloud.obstacles.size() + cloud.floor.size();
    const auto t0 = std::chrono::steady_clock::now();
    last = memory.Insert(cloud.obstacles, cloud.floor, origin,
                         Eigen::Vector2f(static_cast<float>(x), 0.0f));
    const auto t1 = std::chrono::steady_clock::now();
    const Cells2D cells = memory.OccupiedCells2D(0.02f, 1.5f);
    const auto t2 = std::chrono::steady_clock::now();
    ASSERT_FALSE(cells.centres.empty());
    insert_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    query_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "[ memory ] 512x424 decimation 4: %zu points, %zu rays, %zu free + %zu hit voxels; "
      "insert first %.2f ms, median %.2f ms; OccupiedCells2D median %.2f ms; %zu nodes\n",
      points, last.rays, last.free_voxels, last.hit_voxels, insert_ms.front(), median(insert_ms),
      median(query_ms), memory.NodeCount());
}

}  // namespace
}  // namespace autochair::nav::perception
