// The scan against ray-cast truth: ranges of obstacles in view, +inf over seen free floor,
// NaN where the camera sees nothing.
#include "nav/perception/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

float BinCentre(const LaserScan& scan, std::size_t b) {
  return scan.angle_min + (static_cast<float>(b) + 0.5f) * scan.angle_increment;
}

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

TEST(LaserScan, CoversTheCircleInConfiguredBins) {
  PerceptionOptions options = OptionsWith();
  options.scan_angle_increment_deg = 1.0;
  const SceneRun run = RunScene(FlatFloor(), options);
  EXPECT_EQ(run.frame.scan.ranges.size(), 360u);
  EXPECT_NEAR(run.frame.scan.angle_increment, kDeg, 1e-6);
  EXPECT_NEAR(run.frame.scan.angle_min, -M_PI, 1e-6);
  EXPECT_FLOAT_EQ(run.frame.scan.range_max, 4.5f);
  const SceneRun fine = RunScene(FlatFloor());
  EXPECT_EQ(fine.frame.scan.ranges.size(), 720u);
}

TEST(LaserScan, WallStraightAheadReadsItsRange) {
  const Scene scene = WallAhead(2.0);
  for (int decimation : {1, 2, 4}) {
    const SceneRun run = RunScene(scene, OptionsWith(decimation));
    const LaserScan& scan = run.frame.scan;
    int checked = 0;
    for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
      const float angle = BinCentre(scan, b);
      if (std::abs(angle) > 28.0f * kDeg) continue;
      const double truth = ObstacleRangeAlong(scene, angle, 0.05, 1.5, 4.5);
      ASSERT_TRUE(std::isfinite(scan.ranges[b])) << decimation << " bin " << b;
      // Within a voxel of the face: the scan reads voxel centroids.
      EXPECT_NEAR(scan.ranges[b], truth, 0.05) << decimation << " angle " << angle / kDeg;
      EXPECT_LE(scan.ranges[b], truth + 0.03) << decimation << " angle " << angle / kDeg;
      ++checked;
    }
    EXPECT_GT(checked, 100);
    for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
      const float angle = std::abs(BinCentre(scan, b));
      if (angle > 45.0f * kDeg) {
        EXPECT_TRUE(std::isnan(scan.ranges[b])) << b;
      }
    }
  }
}

TEST(LaserScan, ClearFloorIsInfinityAndOutsideTheViewUnknown) {
  const SceneRun run = RunScene(FlatFloor());
  const LaserScan& scan = run.frame.scan;
  int clear = 0;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const float angle = std::abs(BinCentre(scan, b));
    if (angle <= 28.0f * kDeg) {
      EXPECT_TRUE(std::isinf(scan.ranges[b]) && scan.ranges[b] > 0) << angle / kDeg;
      ++clear;
    } else if (angle > 40.0f * kDeg) {
      EXPECT_TRUE(std::isnan(scan.ranges[b])) << angle / kDeg;
    }
    EXPECT_FALSE(std::isfinite(scan.ranges[b]));  // no obstacle anywhere
  }
  EXPECT_GT(clear, 100);
  // The projector knows which bins could ever see floor.
  const PerceptionPipeline pipeline(OptionsWith(), CameraIntrinsics{}, CameraMount{});
  const std::vector<float>& extent = pipeline.scan_projector().visible_floor_extent();
  ASSERT_EQ(extent.size(), scan.ranges.size());
  for (std::size_t b = 0; b < extent.size(); ++b) {
    if (std::abs(BinCentre(scan, b)) > 40.0f * kDeg) {
      EXPECT_EQ(extent[b], 0.0f);
    }
  }
}

TEST(LaserScan, PoleReadsItsRangeAndLeavesTheRestClear) {
  const Scene scene = PoleAt(2.5, 0.5, 0.03);
  const SceneRun run = RunScene(scene);
  const LaserScan& scan = run.frame.scan;
  const float pole_angle = std::atan2(0.5f, 2.5f);
  const float pole_range = std::hypot(2.5f, 0.5f);
  int hits = 0;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const float angle = BinCentre(scan, b);
    if (std::isfinite(scan.ranges[b])) {
      ++hits;
      EXPECT_NEAR(angle, pole_angle, 1.5f * kDeg);
      EXPECT_NEAR(scan.ranges[b], pole_range, 0.05f);
    } else if (std::abs(angle) < 25.0f * kDeg && std::abs(angle - pole_angle) > 3.0f * kDeg) {
      // Clear, except in the pole's shadow where the floor behind it is hidden.
      EXPECT_TRUE(std::isinf(scan.ranges[b])) << angle / kDeg;
    }
  }
  EXPECT_GE(hits, 1);
  EXPECT_LE(hits, 6);  // 3 cm pole + the 5 cm footprint of its voxel: about 1.8° at 2.5 m
}

TEST(LaserScan, DropOffEdgeBlocksTheScan) {
  const SceneRun run = RunScene(StepDown(0.2, 2.5));
  const LaserScan& scan = run.frame.scan;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const float angle = BinCentre(scan, b);
    if (std::abs(angle) > 25.0f * kDeg) continue;
    const double edge = 2.5 / std::cos(angle);
    ASSERT_TRUE(std::isfinite(scan.ranges[b])) << angle / kDeg;
    EXPECT_NEAR(scan.ranges[b], edge, 0.05) << angle / kDeg;
  }
}

TEST(LaserScan, ProjectorOnHandMadeCloud) {
  PerceptionOptions options = OptionsWith();
  const DepthRays rays(CameraIntrinsics{}, CameraMount{}.base_T_camera(), 4);
  const ScanProjector projector(rays, options, 0.5f, 4.5f);
  LabeledCloud cloud;
  cloud.points = {{1.0f, 0.0f, 0.5f}, {2.0f, 0.0f, 0.5f}, {1.0f, 1.0f, 2.0f}, {3.0f, -3.0f, 0.4f}};
  cloud.labels = {PointLabel::kObstacle, PointLabel::kObstacle, PointLabel::kObstacle,
                  PointLabel::kDropOff};
  cloud.labels[2] = PointLabel::kIgnored;
  const LaserScan scan = projector.Project(cloud, TimeFromSeconds(3.0));
  EXPECT_EQ(scan.stamp, TimeFromSeconds(3.0));
  auto bin_of = [&](float angle) {
    return static_cast<std::size_t>(std::floor((angle - scan.angle_min) / scan.angle_increment));
  };
  EXPECT_FLOAT_EQ(scan.ranges[bin_of(0.001f)], 1.0f);      // nearest of the two wins
  EXPECT_TRUE(std::isnan(scan.ranges[bin_of(M_PI / 4)]));  // ignored point: nothing
  EXPECT_NEAR(scan.ranges[bin_of(-M_PI / 4)], std::hypot(3.0f, 3.0f), 1e-5);  // drop-off blocks
  EXPECT_TRUE(std::isnan(scan.ranges[bin_of(M_PI / 2)]));  // no ground seen: unknown
}

}  // namespace
}  // namespace autochair::nav::perception::testing
