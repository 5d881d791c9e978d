#include "nav/doors/wall_extraction.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "nav/doors/wall_clusters.h"

namespace autochair::nav::doors {
namespace {

// A wall x = 3 from y = -2 to 2 with a gap at |y| < 0.45, plus a smaller wall y = 1.5 and noise.
std::vector<Eigen::Vector3f> Room() {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  std::uniform_real_distribution<float> anywhere(0.0f, 3.0f);
  std::vector<Eigen::Vector3f> points;
  for (float y = -2.0f; y <= 2.0f; y += 0.03f) {
    if (std::abs(y) < 0.45f) continue;
    for (float z = 0.1f; z < 1.5f; z += 0.03f) points.emplace_back(3.0f + noise(rng), y, z);
  }
  for (float x = 0.5f; x <= 2.0f; x += 0.03f) {
    for (float z = 0.1f; z < 1.5f; z += 0.03f) points.emplace_back(x, 1.5f + noise(rng), z);
  }
  for (int i = 0; i < 300; ++i) points.emplace_back(anywhere(rng), anywhere(rng), anywhere(rng));
  return points;
}

TEST(WallExtractionTest, FindsTheMostProminentVerticalPlaneFacingTheViewpoint) {
  const std::vector<Eigen::Vector3f> points = Room();
  const std::optional<WallFit> fit = FindWall(points, Eigen::Vector2f::Zero(), DoorOptions{}, 1);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->line.normal.x(), -1.0f, 1e-3f);
  EXPECT_NEAR(fit->line.Across(Eigen::Vector2f(3, 0)), 0.0f, 0.005f);
  EXPECT_GT(fit->line.Across(Eigen::Vector2f::Zero()), 0.0f);
  EXPECT_GT(fit->inliers.size(), 4000u);

  const std::vector<Eigen::Vector3f> rest = RemoveIndices(points, fit->inliers);
  EXPECT_EQ(rest.size(), points.size() - fit->inliers.size());
  const std::optional<WallFit> next = FindWall(rest, Eigen::Vector2f::Zero(), DoorOptions{}, 2);
  ASSERT_TRUE(next);
  EXPECT_NEAR(std::abs(next->line.normal.y()), 1.0f, 1e-3f);
}

TEST(WallExtractionTest, BandSplitsIntoSegmentsAtTheGap) {
  const std::vector<Eigen::Vector3f> points = Room();
  const std::optional<WallFit> fit = FindWall(points, Eigen::Vector2f::Zero(), DoorOptions{}, 1);
  ASSERT_TRUE(fit);
  const DoorOptions options;
  const std::vector<Eigen::Vector3f> band = WallBand(points, fit->line, 0.04f, options);
  for (const Eigen::Vector3f& p : band) {
    EXPECT_GE(p.z(), options.band_min_z);
    EXPECT_LT(p.z(), options.band_max_z);
  }
  const std::vector<WallSegment> segments = ClusterWall(band, fit->line, options);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_LT(segments[0].t_max, segments[1].t_min);
  EXPECT_NEAR(segments[1].t_min - segments[0].t_max, 0.9f, 0.05f);
}

TEST(WallExtractionTest, NoPlaneInTooFewOrHorizontalPoints) {
  std::vector<Eigen::Vector3f> floor;
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) floor.emplace_back(0.02f * i, 0.02f * j, 0.8f);
  }
  EXPECT_FALSE(FindWall(floor, Eigen::Vector2f::Zero(), DoorOptions{}, 1));
  EXPECT_FALSE(FindWall({}, Eigen::Vector2f::Zero(), DoorOptions{}, 1));
}

TEST(WallLineTest, IntersectsNonParallelWalls) {
  const WallLine a{Eigen::Vector2f(-1, 0), -2.0f};  // x = 2
  const WallLine b{Eigen::Vector2f(0, 1), 0.5f};    // y = 0.5
  const std::optional<Eigen::Vector2f> p = Intersect(a, b, 0.2f);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 2.0f, 1e-5f);
  EXPECT_NEAR(p->y(), 0.5f, 1e-5f);
  EXPECT_FALSE(Intersect(a, WallLine{Eigen::Vector2f(1, 0), 1.0f}, 0.2f));
  EXPECT_FALSE(WallLineFromPlane(Eigen::Vector4f(0, 0, 1, -1), Eigen::Vector2f::Zero()));
}

}  // namespace
}  // namespace autochair::nav::doors
