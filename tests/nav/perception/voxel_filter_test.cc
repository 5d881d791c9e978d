#include "nav/perception/voxel_filter.h"

#include <gtest/gtest.h>

#include <limits>

#include "nav/perception/projection.h"

namespace autochair::nav::perception {
namespace {

TEST(VoxelFilter, OnePointPerVoxelAtTheCentroid) {
  LabeledCloud in;
  in.points = {
      {0.01f, 0.01f, 0.01f}, {0.03f, 0.03f, 0.03f}, {0.07f, 0.0f, 0.0f}, {-0.01f, 0.0f, 0.0f}};
  in.labels.assign(4, PointLabel::kGround);
  const LabeledCloud out = VoxelFilter(in, 0.05);
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.02f, 0.02f, 0.02f)));
  EXPECT_TRUE(out.points[1].isApprox(Eigen::Vector3f(0.07f, 0.0f, 0.0f)));
  EXPECT_TRUE(out.points[2].isApprox(Eigen::Vector3f(-0.01f, 0.0f, 0.0f)));  // floor, not trunc
}

TEST(VoxelFilter, TheMoreDangerousLabelWinsAndKeepsItsOwnCentroid) {
  LabeledCloud in;
  in.points = {
      {0.01f, 0.01f, 0.01f}, {0.04f, 0.01f, 0.04f}, {0.02f, 0.01f, 0.01f}, {0.03f, 0.01f, 0.02f}};
  in.labels = {PointLabel::kGround, PointLabel::kObstacle, PointLabel::kGround,
               PointLabel::kDropOff};
  const LabeledCloud out = VoxelFilter(in, 0.05);
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(out.labels[0], PointLabel::kObstacle);
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.04f, 0.01f, 0.04f)));
}

TEST(VoxelFilter, ManyPointsAndNonFinite) {
  LabeledCloud in;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 100000; ++i) {
    in.points.emplace_back(0.001f * (i % 1000), 0.001f * (i / 1000), 0.0f);
    in.labels.push_back(PointLabel::kGround);
  }
  in.points.emplace_back(nan, 0.0f, 0.0f);
  in.labels.push_back(PointLabel::kObstacle);
  const LabeledCloud out = VoxelFilter(in, 0.01);
  EXPECT_EQ(out.points.size(), 100u * 10u);
  for (PointLabel l : out.labels) EXPECT_EQ(l, PointLabel::kGround);
}

TEST(ProjectToCells, CellsPerLabelAndGroundExcludesBlocked) {
  LabeledCloud in;
  in.points = {{0.01f, 0.01f, 0.0f},   {0.02f, 0.02f, 0.5f}, {0.12f, 0.01f, 0.0f},
               {0.12f, -0.01f, -0.2f}, {0.3f, 0.3f, 2.0f},   {0.13f, 0.02f, 0.0f}};
  in.labels = {PointLabel::kGround,  PointLabel::kObstacle, PointLabel::kGround,
               PointLabel::kDropOff, PointLabel::kIgnored,  PointLabel::kGround};
  const ProjectedCells cells = ProjectToCells(in, 0.05);
  ASSERT_EQ(cells.obstacle.size(), 1u);
  EXPECT_TRUE(cells.obstacle[0].isApprox(Eigen::Vector2f(0.025f, 0.025f)));
  ASSERT_EQ(cells.dropoff.size(), 1u);
  EXPECT_TRUE(cells.dropoff[0].isApprox(Eigen::Vector2f(0.125f, -0.025f)));
  ASSERT_EQ(cells.ground.size(), 1u);  // (0.125, 0.025); the first ground cell is an obstacle's
  EXPECT_TRUE(cells.ground[0].isApprox(Eigen::Vector2f(0.125f, 0.025f)));
}

}  // namespace
}  // namespace autochair::nav::perception
