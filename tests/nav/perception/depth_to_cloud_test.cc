#include "nav/perception/depth_to_cloud.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/perception/normals.h"
#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

TEST(DepthRays, DecimatedSizes) {
  const CameraIntrinsics k;
  const CameraMount mount;
  // The contract: decimation 4 gives 256 x 212.
  for (auto [decimation, w, h] : {std::tuple{1, 512, 424}, {2, 512, 212}, {4, 256, 212}}) {
    const DepthRays rays(k, mount.base_T_camera(), decimation);
    EXPECT_EQ(rays.width(), w);
    EXPECT_EQ(rays.height(), h);
    const PixelStrides st = StridesFor(decimation);
    EXPECT_EQ(rays.SourceIndex(rays.size() - 1), (h - 1) * st.y * 512 + (w - 1) * st.x);
  }
}

TEST(DepthRays, CentreRayLooksDownAtThePitch) {
  CameraIntrinsics k;
  k.width = 3;
  k.height = 3;
  k.cx = 1.0;
  k.cy = 1.0;
  CameraMount mount;
  const DepthRays rays(k, mount.base_T_camera(), 1);
  const Eigen::Vector3f& centre = rays.ray(4);
  EXPECT_NEAR(std::atan2(-centre.z(), centre.x()), 25.0 * M_PI / 180.0, 1e-5);
  EXPECT_NEAR(centre.y(), 0.0, 1e-6);
  // It meets the floor 1.2 / sin(25°) along the ray, i.e. at that depth times cos(0).
  const Eigen::Vector3f floor = rays.origin() + rays.floor_depth(4) * centre;
  EXPECT_NEAR(floor.z(), 0.0, 1e-5);
  EXPECT_NEAR(floor.x(), 0.30 + 1.2 / std::tan(25.0 * M_PI / 180.0), 1e-4);
}

TEST(DepthToCloud, FloorPointsLieOnTheFloorAtEveryDecimation) {
  for (int decimation : {1, 2, 4}) {
    const PixelRun run = RunPixels(FlatFloor(), OptionsWith(decimation));
    ASSERT_GT(run.cloud.valid_count, 1000);
    float worst = 0.0f;
    for (int i = 0; i < run.rays.size(); ++i) {
      if (!run.cloud.valid(i)) continue;
      worst = std::max(worst, std::abs(run.cloud.points[i].z()));
      const Eigen::Vector3f& truth = run.rendered.truth_point[run.rays.SourceIndex(i)];
      EXPECT_LT((run.cloud.points[i] - truth).norm(), 0.003f);  // mm rounding of depth
    }
    EXPECT_LT(worst, 0.003f) << decimation;
  }
}

TEST(DepthToCloud, RangeLimitsCutByDepth) {
  const RenderedFrame rendered = RenderScene(FlatFloor());
  const DepthRays rays(CameraIntrinsics{}, CameraMount{}.base_T_camera(), 2);
  Result<OrganizedCloud> cloud = DepthToCloud(rendered.frame, rays, 1.5, 2.5);
  ASSERT_TRUE(cloud.ok());
  int inside = 0;
  for (int i = 0; i < rays.size(); ++i) {
    const float depth = rendered.truth_depth[rays.SourceIndex(i)];
    if (depth <= 0.0f) continue;
    const bool in_range = depth >= 1.5005f && depth <= 2.4995f;
    const bool out_range = depth < 1.4995f || depth > 2.5005f;
    if (in_range) {
      EXPECT_TRUE(cloud->valid(i));
    }
    if (out_range) {
      EXPECT_FALSE(cloud->valid(i));
    }
    // Out-of-range returns keep their depth: it tells where the floor is missing.
    EXPECT_NEAR(cloud->depth[i], depth, 0.001f);
    inside += cloud->valid(i) ? 1 : 0;
  }
  EXPECT_EQ(inside, cloud->valid_count);
  EXPECT_GT(inside, 1000);

  // Through the pipeline: a wall beyond max_range gives no obstacle and cannot read as clear.
  PerceptionOptions options = OptionsWith();
  options.max_range = 2.0;
  const SceneRun run = RunScene(WallAhead(3.5), options);
  EXPECT_TRUE(run.frame.obstacle_cells.empty());
  for (float r : run.frame.scan.ranges) EXPECT_FALSE(std::isinf(r));
  for (const Eigen::Vector2f& c : run.frame.ground_cells) EXPECT_LT(c.norm(), 2.6f);
}

TEST(Normals, FloorAndWallNormals) {
  const PixelRun run = RunPixels(WallAhead(2.5));
  const std::vector<Eigen::Vector3f>& normals = run.normals;
  int floor = 0, wall = 0, floor_good = 0, wall_good = 0;
  for (int i = 0; i < run.rays.size(); ++i) {
    if (!run.cloud.valid(i) || !normals[i].allFinite()) continue;
    EXPECT_NEAR(normals[i].norm(), 1.0f, 1e-4f);
    const Eigen::Vector3f& p = run.cloud.points[i];
    if (p.x() < 2.3f && std::abs(p.z()) < 0.01f) {
      ++floor;
      floor_good += normals[i].z() > 0.999f ? 1 : 0;
    } else if (p.x() > 2.49f && p.z() > 0.15f) {
      ++wall;
      wall_good += normals[i].x() < -0.999f ? 1 : 0;  // facing the camera
    }
  }
  ASSERT_GT(floor, 1000);
  ASSERT_GT(wall, 500);
  EXPECT_GE(floor_good, 0.99 * floor);
  EXPECT_GE(wall_good, 0.97 * wall);
}

}  // namespace
}  // namespace autochair::nav::perception::testing

namespace autochair::nav::perception {
namespace {

// One image row of depths (mm) padded into a 3-row image, queried at column x of the middle.
bool FlyingInRow(const std::vector<std::uint16_t>& row, int x) {
  const int w = static_cast<int>(row.size());
  std::vector<std::uint16_t> image(3 * row.size(), 0);
  std::copy(row.begin(), row.end(), image.begin() + w);
  return IsFlyingPixel(image.data(), w, 3, x, 1);
}

TEST(FlyingPixelTest, MixedPixelsAtDepthEdgesAreFound) {
  // Foreground 1.0 m, background 2.0 m: a pixel at 1.5 m between them is mixed.
  EXPECT_TRUE(FlyingInRow({1000, 1000, 1500, 2000, 2000}, 2));
  // Both edge pixels mixed.
  EXPECT_TRUE(FlyingInRow({1000, 1000, 1300, 1700, 2000, 2000}, 2));
  EXPECT_TRUE(FlyingInRow({1000, 1000, 1300, 1700, 2000, 2000}, 3));
  // The real edge pixels themselves are not.
  EXPECT_FALSE(FlyingInRow({1000, 1000, 1000, 2000, 2000}, 2));
  EXPECT_FALSE(FlyingInRow({1000, 1000, 1000, 2000, 2000}, 3));
}

TEST(FlyingPixelTest, SlantedSurfacesAndThinObjectsStay) {
  // A far floor seen at a grazing angle: 3-4 cm per pixel, monotonic.
  EXPECT_FALSE(FlyingInRow({4000, 4035, 4070, 4105, 4140}, 2));
  // A pole two pixels wide in front of a wall.
  EXPECT_FALSE(FlyingInRow({3000, 3000, 1500, 1500, 3000, 3000}, 2));
  // One pixel wide: nearer than both neighbours, not between them.
  EXPECT_FALSE(FlyingInRow({3000, 3000, 1500, 3000, 3000}, 2));
  // A missing neighbour says nothing.
  EXPECT_FALSE(FlyingInRow({1000, 0, 1500, 2000, 2000}, 2));
}

}  // namespace
}  // namespace autochair::nav::perception
