#include "tests/nav/doors/door_cloud_generator.h"

#include <gtest/gtest.h>

namespace autochair::nav::doors::testing {
namespace {

TEST(DoorCloudGeneratorTest, CameraSizedCloudWithTruthInTheBaseFrame) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{2.0});
  EXPECT_GT(cloud.points.size(), 20000u);
  EXPECT_LE(cloud.points.size(), 256u * 212u);
  EXPECT_NEAR(cloud.true_left.x(), 2.0f, 1e-4f);
  EXPECT_NEAR(cloud.true_left.y(), 0.45f, 1e-4f);  // the chair's left
  EXPECT_NEAR(cloud.true_right.y(), -0.45f, 1e-4f);
  EXPECT_DOUBLE_EQ(cloud.true_width, 0.9);
  // Nothing behind the wall but what the opening shows: the far room's wall.
  int in_opening = 0;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.x() > 2.2f && p.x() < 4.4f && std::abs(p.y()) < 0.4f) ++in_opening;
  }
  EXPECT_EQ(in_opening, 0);
}

TEST(DoorCloudGeneratorTest, LeavesNarrowTheTruthAndSeedsRepeat) {
  DoorScene scene;
  scene.leaf = DoorScene::Leaf::kBoth;
  EXPECT_DOUBLE_EQ(Truth(scene).width, 0.9 - 2 * scene.leaf_thickness);
  const GeneratedCloud a = Generate(scene, View{2.5, 20.0});
  const GeneratedCloud b = Generate(scene, View{2.5, 20.0});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(VoxelCentroids(a.points, 0.05).size(), VoxelCentroids(b.points, 0.05).size());
  EXPECT_LT(VoxelCentroids(a.points, 0.05).size(), a.points.size() / 4);
}

}  // namespace
}  // namespace autochair::nav::doors::testing
