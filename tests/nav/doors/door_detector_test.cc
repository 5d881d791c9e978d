#include "nav/doors/door_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "nav/doors/door_selection.h"
#include "tests/nav/doors/door_cloud_generator.h"

namespace autochair::nav::doors {
namespace {

using testing::Box;
using testing::DoorScene;
using testing::Generate;
using testing::GeneratedCloud;
using testing::View;

std::string Describe(const Door& d) {
  return "door " + std::string(DoorKindName(d.kind)) + " width " + std::to_string(d.width_m) +
         " left (" + std::to_string(d.left.x()) + ", " + std::to_string(d.left.y()) + ") right (" +
         std::to_string(d.right.x()) + ", " + std::to_string(d.right.y()) + ") confidence " +
         std::to_string(d.confidence);
}

// The door ahead of the chair, checked against the truth: width within 2 cm, edges within 3 cm,
// normal toward the chair.
void ExpectTrueDoor(const Result<std::vector<Door>>& result, const GeneratedCloud& cloud,
                    const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const Result<Door> door = PickDoor(*result, Eigen::Vector2f::Zero(), 0.0f);
  ASSERT_TRUE(door.ok()) << door.status().ToString();
  SCOPED_TRACE(Describe(*door));
  EXPECT_NEAR(door->width_m, cloud.true_width, 0.02);
  EXPECT_LT((door->left - cloud.true_left).norm(), 0.03);
  EXPECT_LT((door->right - cloud.true_right).norm(), 0.03);
  EXPECT_NEAR(door->normal.norm(), 1.0f, 1e-4f);
  EXPECT_GT(door->normal.dot(-door->centre), 0.0f);
  EXPECT_GT(door->confidence, 0.0f);
  EXPECT_LE(door->confidence, 1.0f);
  EXPECT_GT(door->points_used, 0);
}

Result<std::vector<Door>> Detect(const GeneratedCloud& cloud) {
  return DoorDetector().Detect(cloud.points);
}

TEST(DoorDetectorTest, SinglePlaneGap) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{});
  const Result<std::vector<Door>> result = Detect(cloud);
  ExpectTrueDoor(result, cloud, "0.90 m gap from 2 m");
  EXPECT_EQ(result->front().kind, DoorKind::kSinglePlane);
}

TEST(DoorDetectorTest, ProtrudingLeafLeftAndRight) {
  for (const DoorScene::Leaf leaf : {DoorScene::Leaf::kLeft, DoorScene::Leaf::kRight}) {
    DoorScene scene;
    scene.leaf = leaf;
    for (const double angle : {-30.0, 0.0, 30.0}) {
      const GeneratedCloud cloud = Generate(scene, View{2.0, angle});
      ExpectTrueDoor(Detect(cloud), cloud,
                     std::string(leaf == DoorScene::Leaf::kLeft ? "left" : "right") +
                         " leaf, from " + std::to_string(angle) + " degrees");
    }
  }
}

TEST(DoorDetectorTest, DoubleDoorway) {
  DoorScene scene;
  scene.width = 1.51;
  for (const double distance : {1.5, 2.0, 3.2}) {
    const GeneratedCloud cloud = Generate(scene, View{distance});
    ExpectTrueDoor(Detect(cloud), cloud, "1.51 m from " + std::to_string(distance) + " m");
  }
}

// The paper's range of starts: 1.0 to 3.2 m away, up to 30 degrees off the door's axis, and
// its narrowest door. At 1.0 m the camera (0.7 m from the wall, 70 degrees wide) sees barely
// 1 m of wall, so only the 0.81 m door has wall beside both edges there.
// A 1.8 m hall entrance with no header at all: as wide as doorways come, with nothing over it.
TEST(DoorDetectorTest, WideEntranceWithoutHeader) {
  DoorScene scene;
  scene.width = 1.80;
  scene.header_z = scene.wall_height;  // no header box
  for (const double distance : {2.3, 3.0}) {
    for (const double angle : {-10.0, 0.0, 10.0}) {
      const GeneratedCloud cloud = Generate(scene, View{distance, angle});
      ExpectTrueDoor(Detect(cloud), cloud,
                     "1.80 m entrance from " + std::to_string(distance) + " m at " +
                         std::to_string(angle) + " degrees");
    }
  }
}

// A leaf open 45 degrees away from the chair leans over the far side of the opening: it is the
// door, not something standing in it, and the straight way through runs along it, leaving
// width * sin(45 degrees) to pass.
TEST(DoorDetectorTest, LeafOpenFortyFiveDegreesLeansOverTheOpening) {
  for (const DoorScene::Leaf leaf : {DoorScene::Leaf::kLeft, DoorScene::Leaf::kRight}) {
    DoorScene scene;
    scene.width = 1.20;
    scene.leaf = leaf;
    scene.leaf_open_deg = 45.0;
    scene.leaf_far_side = true;
    const double hinge = leaf == DoorScene::Leaf::kLeft ? -1.0 : 1.0;
    // Along the leaf from its hinge, in the scene's frame.
    const Eigen::Vector3d d_scene(-hinge * std::sqrt(0.5), std::sqrt(0.5), 0.0);
    for (const double angle : {-15.0, 0.0, 15.0}) {
      const GeneratedCloud cloud = Generate(scene, View{2.2, angle});
      const std::string where = std::string(hinge < 0 ? "left" : "right") + " leaf from " +
                                std::to_string(angle) + " degrees";
      const Result<std::vector<Door>> result = Detect(cloud);
      ExpectTrueDoor(result, cloud, where);
      if (!result.ok()) continue;
      const Door door = *PickDoor(*result, Eigen::Vector2f::Zero(), 0.0f);
      const Eigen::Vector2f along_leaf =
          (cloud.base_T_scene.linear() * d_scene).head<2>().cast<float>();
      EXPECT_EQ(door.kind, DoorKind::kDoublePlane) << where;
      EXPECT_GT(door.axis.dot(along_leaf), std::cos(3.0 * M_PI / 180.0)) << where;
      EXPECT_NEAR(door.passage_width_m, 1.20 * std::sqrt(0.5), 0.04) << where;
    }
  }
}

TEST(DoorDetectorTest, ViewedFromOneToThreeMetresAndThirtyDegreesOff) {
  for (const double width : {0.81, 0.90}) {
    DoorScene scene;
    scene.width = width;
    for (const double distance : {1.0, 1.5, 2.2, 3.2}) {
      if (width > 0.85 && distance < 1.2) continue;
      for (const double angle : {-30.0, -15.0, 0.0, 15.0, 30.0}) {
        const GeneratedCloud cloud = Generate(scene, View{distance, angle});
        ExpectTrueDoor(Detect(cloud), cloud,
                       std::to_string(width) + " m door from " + std::to_string(distance) +
                           " m at " + std::to_string(angle) + " degrees");
      }
    }
  }
}

TEST(DoorDetectorTest, ChairTurnedAwayFromTheDoor) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{2.5, 10.0, 20.0});
  ExpectTrueDoor(Detect(cloud), cloud, "yaw 20 degrees off the door");
}

TEST(DoorDetectorTest, BookshelfAndCoatRackBesideTheFrame) {
  DoorScene scene;
  scene.extras = testing::Bookshelf(-0.45 - 0.15 - 0.8, -0.45 - 0.15);
  for (const Box& b : testing::CoatRack(0.45 + 0.45, -0.30)) scene.extras.push_back(b);
  for (const double angle : {-15.0, 0.0, 15.0}) {
    const GeneratedCloud cloud = Generate(scene, View{2.2, angle});
    ExpectTrueDoor(Detect(cloud), cloud, "furniture, from " + std::to_string(angle) + " degrees");
  }
}

// A desk's legs make a gap in a 2D scan at leg height; in 3D the wall runs on behind it.
TEST(DoorDetectorTest, DeskAgainstAWallIsNoDoor) {
  DoorScene scene;
  scene.opening = false;
  scene.extras = testing::Desk(-0.6, 0.6, -0.7, 0.0);
  const Result<std::vector<Door>> result = Detect(Generate(scene, View{2.0}));
  ASSERT_FALSE(result.ok()) << Describe(result->front());
  EXPECT_EQ(result.status().code(), "no_door");
}

// A desk standing in an opening: the gap is there, but so is the desk top across it.
TEST(DoorDetectorTest, DeskInAnOpeningIsNoDoor) {
  DoorScene scene;
  scene.extras = testing::Desk(-0.44, 0.44, -0.35, 0.35);
  const Result<std::vector<Door>> result = Detect(Generate(scene, View{2.0}));
  ASSERT_FALSE(result.ok()) << Describe(result->front());
  EXPECT_TRUE(result.status().code() == "no_door" || result.status().code() == "blocked")
      << result.status().ToString();
}

TEST(DoorDetectorTest, BoxInTheOpeningBlocksIt) {
  DoorScene scene;
  scene.extras = {Box{Eigen::Vector3d(-0.2, -0.2, 0.0), Eigen::Vector3d(0.2, 0.2, 0.4)}};
  const Result<std::vector<Door>> result = Detect(Generate(scene, View{2.0}));
  ASSERT_FALSE(result.ok()) << Describe(result->front());
  EXPECT_EQ(result.status().code(), "blocked") << result.status().ToString();
}

TEST(DoorDetectorTest, GapNarrowerThanTheChairIsTooNarrow) {
  DoorScene scene;
  scene.width = 0.60;
  const Result<std::vector<Door>> result = Detect(Generate(scene, View{2.0}));
  ASSERT_FALSE(result.ok()) << Describe(result->front());
  EXPECT_EQ(result.status().code(), "too_narrow") << result.status().ToString();
}

TEST(DoorDetectorTest, NarrowerChairFitsThroughTheSameGap) {
  DoorScene scene;
  scene.width = 0.70;
  ChairModel chair;
  chair.width = 0.58;
  const GeneratedCloud cloud = Generate(scene, View{2.0});
  EXPECT_EQ(Detect(cloud).status().code(), "too_narrow");
  ExpectTrueDoor(DoorDetector(DoorOptions{}, chair).Detect(cloud.points), cloud, "0.58 m chair");
}

TEST(DoorDetectorTest, LowHeaderIsRejected) {
  DoorScene scene;
  scene.header_z = 1.20;
  for (const double distance : {1.5, 2.5}) {
    const Result<std::vector<Door>> result = Detect(Generate(scene, View{distance}));
    ASSERT_FALSE(result.ok()) << Describe(result->front());
    EXPECT_EQ(result.status().code(), "low_header") << result.status().ToString();
  }
}

TEST(DoorDetectorTest, EmptyCloudIsTooFewPoints) {
  const Result<std::vector<Door>> result = DoorDetector().Detect(std::vector<Eigen::Vector3f>{});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "too_few_points");
}

TEST(DoorDetectorTest, CloudWithoutWallsIsNoWall) {
  std::vector<Eigen::Vector3f> points;  // a horizontal table top only
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) points.emplace_back(1.0f + 0.02f * i, 0.02f * j, 0.75f);
  }
  const Result<std::vector<Door>> result = DoorDetector().Detect(points);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "no_wall") << result.status().ToString();
}

TEST(DoorDetectorTest, NonFinitePointsAreIgnored) {
  GeneratedCloud cloud = Generate(DoorScene{}, View{});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < cloud.points.size(); i += 3) cloud.points[i].x() = nan;
  cloud.points.emplace_back(inf, 0.0f, 1.0f);
  cloud.points.emplace_back(nan, nan, nan);
  ExpectTrueDoor(Detect(cloud), cloud, "a third of the points NaN");
  std::vector<Eigen::Vector3f> all_nan(5000, Eigen::Vector3f(nan, nan, nan));
  EXPECT_EQ(DoorDetector().Detect(all_nan).status().code(), "too_few_points");
}

TEST(DoorDetectorTest, FloorPointsAreIgnored) {
  testing::CloudSettings settings;
  settings.floor = true;
  const GeneratedCloud cloud = Generate(DoorScene{}, View{}, settings);
  ExpectTrueDoor(Detect(cloud), cloud, "with the floor");
}

// With the door's own wall cut away, only the far room's wall is left: no door there.
TEST(DoorDetectorTest, ApproachCutDropsPointsBeyondIt) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{2.0});
  DetectRequest request;
  request.cut = ApproachCut{Eigen::Vector2f::Zero(), Eigen::Vector2f::UnitX(), 2.5f};
  ExpectTrueDoor(DoorDetector().Detect(cloud.points, request), cloud, "cut beyond the door");
  request.cut->max_distance = 1.0f;  // everything is farther
  EXPECT_EQ(DoorDetector().Detect(cloud.points, request).status().code(), "too_few_points");
}

TEST(DoorDetectorTest, LabeledCloudUsesObstaclePoints) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{});
  perception::LabeledCloud labeled;
  for (const Eigen::Vector3f& p : cloud.points) {
    labeled.points.push_back(p);
    labeled.labels.push_back(p.z() > 1.5f ? perception::PointLabel::kIgnored
                                          : perception::PointLabel::kObstacle);
  }
  // Ground-labelled points inside the opening must not block it.
  for (int i = 0; i < 200; ++i) {
    labeled.points.emplace_back(2.0f, -0.3f + 0.003f * i, 0.3f);
    labeled.labels.push_back(perception::PointLabel::kGround);
  }
  ExpectTrueDoor(DoorDetector().Detect(labeled), cloud, "labelled cloud");
}

// What perception hands over: 5 cm voxel centroids. Edges are then only known to a voxel.
TEST(DoorDetectorTest, VoxelledInputStillFindsTheDoor) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{2.0});
  const Result<std::vector<Door>> result =
      DoorDetector().Detect(testing::VoxelCentroids(cloud.points, 0.05));
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_NEAR(result->front().width_m, cloud.true_width, 0.05);
}

TEST(DoorDetectorTest, SameCloudSameAnswer) {
  const GeneratedCloud cloud = Generate(DoorScene{}, View{2.4, 20.0});
  const Result<std::vector<Door>> a = Detect(cloud);
  const Result<std::vector<Door>> b = Detect(cloud);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  EXPECT_EQ(a->front().left, b->front().left);
  EXPECT_EQ(a->front().right, b->front().right);
}

TEST(DoorDetectorTest, InvalidOptionsFailEveryCall) {
  DoorOptions options;
  options.band_min_z = 1.2;
  options.band_max_z = 0.8;
  const DoorDetector detector(options);
  EXPECT_EQ(detector.status().code(), "invalid_config");
  EXPECT_EQ(detector.Detect(Generate(DoorScene{}, View{}).points).status().code(),
            "invalid_config");
}

}  // namespace
}  // namespace autochair::nav::doors
