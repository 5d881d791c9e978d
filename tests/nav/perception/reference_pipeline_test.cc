#include "nav/perception/reference_pipeline.h"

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

// The chair at the origin of the world, default mount and Kinect v2 intrinsics.
RgbdFrame RenderAtOrigin(const Scene& scene, const CameraIntrinsics& k = {},
                         const CameraMount& mount = {}) {
  return testing::Render(scene, k, mount.base_T_camera());
}

struct LabelCounts {
  int ground = 0;
  int obstacle = 0;
  int ignored = 0;
  int dropoff = 0;
};
template <class Predicate>
LabelCounts Count(const LabeledCloud& cloud, Predicate where) {
  LabelCounts c;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!where(cloud.points[i])) continue;
    switch (cloud.labels[i]) {
      case PointLabel::kGround:
        ++c.ground;
        break;
      case PointLabel::kObstacle:
        ++c.obstacle;
        break;
      case PointLabel::kIgnored:
        ++c.ignored;
        break;
      case PointLabel::kDropOff:
        ++c.dropoff;
        break;
    }
  }
  return c;
}

PerceptionFrame RunPipeline(const Scene& scene, const PerceptionOptions& options = {}) {
  ReferencePipeline pipeline(CameraIntrinsics{}, CameraMount{}, options);
  Result<PerceptionFrame> out = pipeline.Process(RenderAtOrigin(scene));
  EXPECT_TRUE(out.ok()) << out.status().ToString();
  return out.ok() ? std::move(out).value() : PerceptionFrame{};
}

TEST(ReferencePipelineTest, FlatFloorIsGround) {
  const PerceptionFrame f = RunPipeline(Scene{true, {}});
  ASSERT_EQ(f.cloud.points.size(), f.cloud.labels.size());
  ASSERT_GT(f.cloud.points.size(), 1000u);
  const LabelCounts c = Count(f.cloud, [](const Eigen::Vector3f&) { return true; });
  std::printf("[ reference ] floor: %d ground, %d obstacle of %zu points\n", c.ground, c.obstacle,
              f.cloud.points.size());
  // Nearly all; the far rows are up to 18 cm apart at decimation 4, where a normal is unsure.
  EXPECT_GE(c.ground, static_cast<int>(0.98 * f.cloud.points.size()));
  EXPECT_EQ(c.dropoff, 0);
  EXPECT_EQ(c.ignored, 0);
  // Every point is on the floor and within the cut range.
  for (const Eigen::Vector3f& p : f.cloud.points) EXPECT_NEAR(p.z(), 0.0f, 0.01f);
  EXPECT_GT(f.ground_cells.size(), 1000u);
  EXPECT_TRUE(f.dropoff_cells.empty());
  EXPECT_FLOAT_EQ(f.cell_size, 0.05f);
  // The scan sees no obstacle straight ahead and is clear along the floor.
  const LaserScan& s = f.scan;
  ASSERT_FALSE(s.ranges.empty());
  const int ahead = static_cast<int>(std::floor((0.0f - s.angle_min) / s.angle_increment));
  ASSERT_GE(ahead, 0);
  ASSERT_LT(ahead, static_cast<int>(s.ranges.size()));
  EXPECT_EQ(s.ranges[ahead], LaserScan::kClear);
  EXPECT_LT(s.angle_min, -0.5f);  // covers the camera's 70 degree field of view
  EXPECT_GT(s.angle_min + s.angle_increment * s.ranges.size(), 0.5f);
}

TEST(ReferencePipelineTest, WallGivesObstacleCellsAtItsDistance) {
  // A wall 3 m ahead of the axle (2.7 m ahead of the camera).
  const PerceptionFrame f = RunPipeline(Scene{true, {Box{{3.0, -4.0, 0.0}, {3.2, 4.0, 3.0}}}});
  const LabelCounts wall =
      Count(f.cloud, [](const Eigen::Vector3f& p) { return p.x() > 2.95f && p.z() > 0.15f; });
  EXPECT_GT(wall.obstacle, 100);
  EXPECT_EQ(wall.ground, 0);
  ASSERT_FALSE(f.obstacle_cells.empty());
  for (const Eigen::Vector2f& c : f.obstacle_cells) {
    // The wall's cells, and floor next to it whose normals lean on the wall (normal radius).
    EXPECT_GT(c.x(), 2.8f) << c.transpose();
    EXPECT_LT(c.x(), 3.1f) << c.transpose();
  }
  const int near_ahead = static_cast<int>(
      std::count_if(f.obstacle_cells.begin(), f.obstacle_cells.end(),
                    [](const Eigen::Vector2f& c) { return std::abs(c.y()) < 1.0f; }));
  EXPECT_GE(near_ahead, 30);  // the wall is continuous across 2 m
  // Scan: the wall at 3 m / cos(bearing) in every bin that sees it.
  const LaserScan& s = f.scan;
  int walls = 0;
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    const float bearing = s.angle_min + (i + 0.5f) * s.angle_increment;
    if (std::abs(bearing) > 0.5f) continue;
    ASSERT_TRUE(std::isfinite(s.ranges[i])) << "bin " << i;
    EXPECT_NEAR(s.ranges[i] * std::cos(bearing), 3.0f, 0.15f) << "bin " << i;
    ++walls;
  }
  EXPECT_GT(walls, 50);
  // The floor in front of the wall stays ground.
  const LabelCounts floor =
      Count(f.cloud, [](const Eigen::Vector3f& p) { return p.x() < 2.7f && p.z() < 0.05f; });
  EXPECT_GT(floor.ground, 500);
  EXPECT_LE(floor.obstacle, floor.ground / 100);
}

TEST(ReferencePipelineTest, TableTopIsAnObstacle) {
  // A horizontal surface, but 0.70 m up: its centroid is far above ground_centroid_max.
  const PerceptionFrame f = RunPipeline(Scene{true, {Box{{1.5, -0.5, 0.66}, {2.5, 0.5, 0.70}}}});
  const LabelCounts top =
      Count(f.cloud, [](const Eigen::Vector3f& p) { return p.z() > 0.6f && p.z() < 0.75f; });
  EXPECT_GT(top.obstacle, 100);
  EXPECT_EQ(top.ground, 0);
  auto has_cell = [&](float x, float y) {
    return std::any_of(f.obstacle_cells.begin(), f.obstacle_cells.end(),
                       [&](const Eigen::Vector2f& c) {
                         return std::abs(c.x() - x) <= 0.03f && std::abs(c.y() - y) <= 0.03f;
                       });
  };
  EXPECT_TRUE(has_cell(2.025f, 0.025f));
  EXPECT_TRUE(has_cell(1.575f, -0.425f));
  // Floor before the table is ground.
  const LabelCounts floor =
      Count(f.cloud, [](const Eigen::Vector3f& p) { return p.x() < 1.4f && p.z() < 0.05f; });
  EXPECT_GT(floor.ground, 200);
  EXPECT_EQ(floor.obstacle, 0);
}

TEST(ReferencePipelineTest, PointsAboveMaxObstacleHeightAreIgnored) {
  PerceptionOptions options;
  options.max_obstacle_height = 1.0;
  const PerceptionFrame f =
      RunPipeline(Scene{true, {Box{{2.5, -4.0, 0.0}, {2.7, 4.0, 3.0}}}}, options);
  int ignored = 0;
  for (std::size_t i = 0; i < f.cloud.points.size(); ++i) {
    const bool above = f.cloud.points[i].z() > 1.0f;
    EXPECT_EQ(f.cloud.labels[i] == PointLabel::kIgnored, above) << f.cloud.points[i].transpose();
    ignored += above;
  }
  EXPECT_GT(ignored, 50);
  // Ignored points make no obstacle cells of their own: the cells are the wall's below 1 m.
  for (const Eigen::Vector2f& c : f.obstacle_cells) EXPECT_NEAR(c.x(), 2.5f, 0.3f);
}

TEST(ReferencePipelineTest, DepthBeyondRangeIsCut) {
  PerceptionOptions options;
  options.max_range = 2.5;
  const PerceptionFrame f = RunPipeline(Scene{true, {}}, options);
  const Eigen::Vector3f camera = CameraMount{}.base_T_camera().translation().cast<float>();
  for (const Eigen::Vector3f& p : f.cloud.points) {
    // Voxel centroids can sit up to a voxel beyond the cut.
    EXPECT_LT((p - camera).norm(), 2.5f / std::cos(0.62f) + 0.05f);
  }
}

TEST(ReferencePipelineTest, RejectsFramesOfTheWrongSize) {
  ReferencePipeline pipeline(CameraIntrinsics{}, CameraMount{}, PerceptionOptions{});
  RgbdFrame frame;
  frame.depth_mm.assign(100, 1000);
  const Result<PerceptionFrame> bad = pipeline.Process(frame);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), "invalid_frame");

  CameraIntrinsics small;
  small.width = 256;
  small.height = 212;
  RgbdFrame other = RenderAtOrigin(Scene{true, {}}, small);
  const Result<PerceptionFrame> mismatch = pipeline.Process(other);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_EQ(mismatch.status().code(), "invalid_frame");
}

TEST(ReferencePipelineTest, StampIsTheFrames) {
  ReferencePipeline pipeline(CameraIntrinsics{}, CameraMount{}, PerceptionOptions{});
  RgbdFrame frame = RenderAtOrigin(Scene{true, {}});
  frame.stamp = TimeFromSeconds(12.5);
  const Result<PerceptionFrame> out = pipeline.Process(frame);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->stamp, frame.stamp);
  EXPECT_EQ(out->scan.stamp, frame.stamp);
}

// Timing on a full 512 x 424 frame: printed, never asserted.
TEST(ReferencePipelineTest, PrintsTimePerFrame) {
  const Scene room{true,
                   {Box{{4.0, -3.0, 0.0}, {4.2, 3.0, 2.5}},     // wall
                    Box{{2.0, -0.8, 0.0}, {2.4, -0.4, 0.8}},    // box
                    Box{{2.5, 0.3, 0.66}, {3.5, 1.3, 0.70}}}};  // table top
  const RgbdFrame frame = RenderAtOrigin(room);
  for (int decimation : {4, 2, 1}) {
    PerceptionOptions options;
    options.decimation = decimation;
    ReferencePipeline pipeline(CameraIntrinsics{}, CameraMount{}, options);
    std::vector<double> ms;
    std::size_t points = 0;
    for (int i = 0; i < (decimation == 4 ? 30 : 10); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const Result<PerceptionFrame> out = pipeline.Process(frame);
      const auto t1 = std::chrono::steady_clock::now();
      ASSERT_TRUE(out.ok());
      points = out->cloud.points.size();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("[ reference ] 512x424 decimation %d, 5 cm voxels: %zu points, median %.2f ms\n",
                decimation, points, ms[ms.size() / 2]);
  }
}

}  // namespace
}  // namespace autochair::nav::perception
