// The generator itself: geometry against closed forms, truth labels, seeded noise.
#include "tests/nav/perception/synthetic_frames.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nav/perception/scene_metrics.h"

namespace autochair::nav::perception::testing {
namespace {

TEST(SyntheticFrames, FlatFloorDepthMatchesTheClosedForm) {
  RenderOptions options;
  const RenderedFrame r = Render(FlatFloor(), options);
  const CameraIntrinsics& k = options.intrinsics;
  // Any pixel's ray has unit optical z, and its base-frame height component is
  // -(sin 25° + y cos 25°) with y = (v - cy) / fy, so the floor is at depth 1.2 / that.
  const int u = 256;
  for (int v = 220; v < k.height; v += 20) {
    const int i = v * k.width + u;
    ASSERT_TRUE(r.hit[i]);
    const double a = 25.0 * M_PI / 180.0;
    const double depth = 1.2 / (std::sin(a) + (v - k.cy) / k.fy * std::cos(a));
    EXPECT_NEAR(r.frame.depth_mm[i] * 0.001, depth, 0.0011) << v;
    EXPECT_EQ(r.truth[i], PointLabel::kGround);
    EXPECT_NEAR(r.truth_point[i].z(), 0.0f, 1e-5f);
  }
  // Rows above the horizon see nothing within the sensor's 8 m.
  EXPECT_FALSE(r.hit[10 * k.width + u]);
}

TEST(SyntheticFrames, TruthLabelsFollowHeights) {
  const RenderedFrame wall = Render(WallAhead(4.0), RenderOptions{});
  int ignored = 0, obstacle = 0;
  for (std::size_t i = 0; i < wall.truth.size(); ++i) {
    if (!wall.hit[i]) continue;
    if (wall.truth[i] == PointLabel::kIgnored) {
      ++ignored;
      EXPECT_GT(wall.truth_point[i].z(), 1.5f);
    }
    if (wall.truth[i] == PointLabel::kObstacle) {
      ++obstacle;
      EXPECT_NEAR(wall.truth_point[i].x(), 4.0f, 1e-4f);
    }
  }
  EXPECT_GT(ignored, 0);
  EXPECT_GT(obstacle, 10000);
  const RenderedFrame step = Render(StepDown(0.2, 2.0), RenderOptions{});
  int dropoff = 0;
  for (std::size_t i = 0; i < step.truth.size(); ++i) {
    if (step.hit[i] && step.truth[i] == PointLabel::kDropOff) {
      ++dropoff;
      EXPECT_NEAR(step.truth_point[i].z(), -0.2f, 1e-4f);
    }
  }
  EXPECT_GT(dropoff, 1000);
  EXPECT_EQ(step.truth_dropoff_edges.size(), static_cast<std::size_t>(dropoff));
  for (const Eigen::Vector3f& e : step.truth_dropoff_edges) EXPECT_GE(e.x(), 2.0f - 1e-4f);
}

TEST(SyntheticFrames, ShapesAreWhereTheySayTheyAre) {
  const Eigen::Vector3d origin(0.0, 0.0, 0.5);
  EXPECT_NEAR(CastRay(PoleAt(2.0, 0.0, 0.04), origin, Eigen::Vector3d::UnitX()).t, 1.98, 1e-9);
  const RayHit ramp =
      CastRay(RampUp(10.0, 1.0), Eigen::Vector3d(2.0, 0.0, 1.0), -Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(ramp.t, 1.0 - std::tan(10.0 * M_PI / 180.0), 1e-9);
  EXPECT_EQ(ramp.label, PointLabel::kGround);
  EXPECT_EQ(
      CastRay(RampUp(25.0, 1.0), Eigen::Vector3d(1.2, 0.0, 1.0), -Eigen::Vector3d::UnitZ()).label,
      PointLabel::kObstacle);
  const Scene table = TableAhead(1.0, 0.7);
  EXPECT_NEAR(CastRay(table, Eigen::Vector3d(1.4, 0.0, 2.0), -Eigen::Vector3d::UnitZ()).t, 1.3,
              1e-9);
  EXPECT_NEAR(CastRay(table, Eigen::Vector3d(1.4, 0.0, 0.3), -Eigen::Vector3d::UnitZ()).t, 0.3,
              1e-9);  // under the top: the floor
  const Scene hole = HoleAhead(1.0, 2.0, 0.5, 0.4);
  EXPECT_NEAR(CastRay(hole, Eigen::Vector3d(1.5, 0.0, 1.0), -Eigen::Vector3d::UnitZ()).t, 1.4,
              1e-9);
  EXPECT_NEAR(CastRay(hole, Eigen::Vector3d(1.5, 0.7, 1.0), -Eigen::Vector3d::UnitZ()).t, 1.0,
              1e-9);
  EXPECT_NEAR(ObstacleRangeAlong(WallAhead(3.0), 0.0, 0.05, 1.0, 10.0), 3.0, 1e-9);
  EXPECT_TRUE(std::isinf(ObstacleRangeAlong(FlatFloor(), 0.3, 0.05, 1.0, 10.0)));
}

TEST(SyntheticFrames, NoiseIsSeededAndScaledByDepth) {
  RenderOptions options;
  options.noise = true;
  options.seed = 42;
  const RenderedFrame a = Render(FlatFloor(), options);
  const RenderedFrame b = Render(FlatFloor(), options);
  EXPECT_EQ(a.frame.depth_mm, b.frame.depth_mm);
  options.seed = 43;
  const RenderedFrame c = Render(FlatFloor(), options);
  EXPECT_NE(a.frame.depth_mm, c.frame.depth_mm);
  // Empirical sigma near 1.5 m and near 3.5 m against the model.
  for (double centre : {1.5, 3.5}) {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < a.truth_depth.size(); ++i) {
      if (!a.hit[i] || std::abs(a.truth_depth[i] - centre) > 0.05) continue;
      const double e = a.frame.depth_mm[i] * 0.001 - a.truth_depth[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
    ASSERT_GT(n, 500);
    const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    const double model = 0.0012 + 0.0019 * (centre - 0.4) * (centre - 0.4);
    EXPECT_NEAR(sigma, model, 0.15 * model + 0.0003) << centre;
  }
}

TEST(SceneMetrics, RecallPrecisionWithTolerance) {
  const std::vector<Eigen::Vector2f> truth = {{1.025f, 0.025f}, {1.075f, 0.025f}, {3.0f, 3.0f}};
  const std::vector<Eigen::Vector2f> detected = {{1.075f, 0.075f}, {2.0f, 0.0f}};
  const CellScore s = ScoreCells(detected, truth, 0.05, 4.0, 1);
  EXPECT_EQ(s.truth, 2);  // (3, 3) is beyond 4 m
  EXPECT_EQ(s.detected, 2);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(
      GroundFalseObstacleRate({{0.525f, 0.025f}}, {{0.525f, 0.025f}, {0.6f, 0.0f}}, {}, 0.05), 0.5);
}

}  // namespace
}  // namespace autochair::nav::perception::testing
