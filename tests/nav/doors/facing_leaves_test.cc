#include "nav/doors/facing_leaves.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nav/doors/door_detector.h"
#include "nav/doors/door_selection.h"
#include "tests/nav/doors/door_cloud_generator.h"

namespace autochair::nav::doors {
namespace {

using testing::Box;
using testing::DoorScene;
using testing::Generate;
using testing::GeneratedCloud;
using testing::View;

// A 1.50 m double doorway from the side both leaves open toward, the chair between them: the
// leaves hide the wall beside both edges and the header is above the camera's view.
DoorScene DoubleDoorwayLeavesTowardTheChair() {
  DoorScene scene;
  scene.width = 1.50;
  scene.leaf = DoorScene::Leaf::kBoth;
  return scene;
}

TEST(FacingLeavesTest, DoubleDoorwayWithBothLeavesTowardTheChair) {
  const DoorScene scene = DoubleDoorwayLeavesTowardTheChair();
  for (const double distance : {1.9, 2.2}) {
    for (const double angle : {-5.0, 0.0, 5.0}) {
      const GeneratedCloud cloud = Generate(scene, View{distance, angle});
      const std::string where =
          "from " + std::to_string(distance) + " m at " + std::to_string(angle) + " degrees";
      SCOPED_TRACE(where);
      const Result<std::vector<Door>> result = DoorDetector().Detect(cloud.points);
      EXPECT_TRUE(result.ok()) << result.status().ToString();
      if (!result.ok()) continue;
      const Result<Door> door = PickDoor(*result, Eigen::Vector2f::Zero(), 0.0f);
      EXPECT_TRUE(door.ok()) << door.status().ToString();
      if (!door.ok()) continue;
      EXPECT_EQ(door->kind, DoorKind::kFacingLeaves) << DoorKindName(door->kind);
      // 3 cm: in this scene the leaves stand inside the opening, the wall's end face 4 cm behind
      // each leaf's inner face, and at the nearer, grazing views it joins the leaf's plane fit.
      EXPECT_NEAR(door->width_m, cloud.true_width, 0.03);
      EXPECT_LT((door->left - cloud.true_left).norm(), 0.03);
      EXPECT_LT((door->right - cloud.true_right).norm(), 0.03);
      EXPECT_GT(door->normal.dot(-door->centre), 0.0f);
      EXPECT_NEAR(door->passage_width_m, door->width_m, 1e-4f);
      EXPECT_GT(door->confidence, 0.0f);
    }
  }
}

// A 1.5 m corridor, its walls running on past the camera's 4.5 m range: two parallel planes a
// door's width apart whose far ends are only where the range cuts them. No door.
GeneratedCloud Corridor() {
  DoorScene scene;
  scene.opening = false;
  scene.far_wall = 0;
  scene.wall_half_length = 0.5;  // the scene's wall, 8 m ahead: out of range
  for (const double x : {-0.87, 0.75}) {
    scene.extras.push_back(Box{Eigen::Vector3d(x, -9.0, 0.0), Eigen::Vector3d(x + 0.12, 1.0, 2.5)});
  }
  return Generate(scene, View{8.0, 0.0});
}

TEST(FacingLeavesTest, CorridorCutAtRangeIsNoDoor) {
  const GeneratedCloud cloud = Corridor();
  const Result<std::vector<Door>> result = DoorDetector().Detect(cloud.points);
  EXPECT_TRUE(!result.ok() || result->empty())
      << result->size() << " doors, first " << DoorKindName(result->front().kind) << " width "
      << result->front().width_m;
}

// Even with leaves allowed as long as the corridor's walls, their ends at the range's edge are
// no hinges.
TEST(FacingLeavesTest, CorridorWallsEndingAtTheRangeAreNoHinges) {
  const GeneratedCloud cloud = Corridor();
  DoorOptions options;
  options.facing_max_leaf_length = 6.0;
  const Result<std::vector<Door>> result = DoorDetector(options).Detect(cloud.points);
  EXPECT_TRUE(!result.ok() || result->empty());
  // ... while the same walls ending 3 m away, within range, would be.
  options.facing_max_end_range = 6.0;
  const Result<std::vector<Door>> relaxed = DoorDetector(options).Detect(cloud.points);
  ASSERT_TRUE(relaxed.ok()) << relaxed.status().ToString();
  EXPECT_EQ(relaxed->front().kind, DoorKind::kFacingLeaves);
}

// Two leaves 1.5 m apart, from 1.5 to 2.3 m ahead of the viewpoint (walls given as views, along
// y): the edges are their far ends. A plane that goes on past a gap is a corridor's wall, its end
// before the gap no hinge.
TEST(FacingLeavesTest, FarEndsAreTheEdgesUnlessThePlaneGoesOn) {
  const DoorOptions options;
  // x = -0.75 facing +x (along-wall t = y), and x = +0.75 facing -x (t = -y).
  WallView a{WallLine{Eigen::Vector2f(1, 0), -0.75f}, {{1.5f, 2.3f, 40}}, {}};
  const WallView b{WallLine{Eigen::Vector2f(-1, 0), -0.75f}, {{-2.3f, -1.5f, 40}}, {}};
  const std::vector<DoorCandidate> found =
      FacingLeavesCandidates(a, b, Eigen::Vector2f::Zero(), options);
  ASSERT_EQ(found.size(), 1u);
  const DoorCandidate& c = found.front();
  EXPECT_EQ(c.kind, DoorKind::kFacingLeaves);
  EXPECT_NEAR(c.width(), 1.5f, 1e-4f);
  EXPECT_LT((c.line.PointAt(c.t_left) - Eigen::Vector2f(-0.75f, 2.3f)).norm(), 1e-4f);
  EXPECT_LT((c.line.PointAt(c.t_right) - Eigen::Vector2f(0.75f, 2.3f)).norm(), 1e-4f);
  EXPECT_GT(c.line.normal.dot(-c.line.PointAt(c.t_left)), 0.0f);  // toward the viewpoint

  a.segments.push_back({2.6f, 3.2f, 40});  // the wall goes on 0.3 m past the gap
  EXPECT_TRUE(FacingLeavesCandidates(a, b, Eigen::Vector2f::Zero(), options).empty());
  a.segments.back() = {2.3f + static_cast<float>(options.facing_clear_beyond_m) + 0.1f, 3.5f, 40};
  EXPECT_EQ(FacingLeavesCandidates(a, b, Eigen::Vector2f::Zero(), options).size(), 1u);
}

}  // namespace
}  // namespace autochair::nav::doors
