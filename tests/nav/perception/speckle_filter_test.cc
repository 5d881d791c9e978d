#include "nav/perception/speckle_filter.h"

#include <gtest/gtest.h>

namespace autochair::nav::perception {
namespace {

TEST(SpeckleFilterTest, LoneObstaclePointsGoSupportedOnesStay) {
  LabeledCloud cloud;
  // A surface: ten points in one cell.
  for (int i = 0; i < 10; ++i) {
    cloud.points.emplace_back(2.01f, 0.01f, 0.1f * i);
    cloud.labels.push_back(PointLabel::kObstacle);
  }
  // A phantom: two points in another cell, and a ground point there that must stay.
  cloud.points.emplace_back(3.01f, 1.01f, 0.5f);
  cloud.labels.push_back(PointLabel::kObstacle);
  cloud.points.emplace_back(3.02f, 1.02f, 0.7f);
  cloud.labels.push_back(PointLabel::kObstacle);
  cloud.points.emplace_back(3.03f, 1.03f, 0.0f);
  cloud.labels.push_back(PointLabel::kGround);
  EXPECT_EQ(RemoveObstacleSpeckles(cloud, 0.05, 3), 2);
  ASSERT_EQ(cloud.points.size(), 11u);
  EXPECT_EQ(cloud.labels.back(), PointLabel::kGround);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(cloud.labels[i], PointLabel::kObstacle);
}

TEST(SpeckleFilterTest, SupportOneDisablesIt) {
  LabeledCloud cloud;
  cloud.points.emplace_back(1.0f, 1.0f, 0.5f);
  cloud.labels.push_back(PointLabel::kObstacle);
  EXPECT_EQ(RemoveObstacleSpeckles(cloud, 0.05, 1), 0);
  EXPECT_EQ(cloud.points.size(), 1u);
}

}  // namespace
}  // namespace autochair::nav::perception
