#include "hw/sim/collision.h"

#include <gtest/gtest.h>

#include <numbers>

namespace autochair::hw::sim {
namespace {

SolidBox WallBox(Eigen::Vector2d center, double len, double yaw, double z0 = 0, double z1 = 2.4) {
  SolidBox b;
  b.center = center;
  b.half_size = Eigen::Vector2d(len / 2, 0.06);
  b.yaw = yaw;
  b.z_bottom = z0;
  b.z_top = z1;
  b.name = "wall";
  b.hit_class = HitClass::kWall;
  return b;
}

TEST(CollisionTest, RectanglesOverlapBySeparatingAxes) {
  const OrientedRect a{{0, 0}, {1, 0.5}, 0};
  EXPECT_TRUE(RectsOverlap(a, {{1.9, 0}, {1, 0.5}, 0}));
  EXPECT_FALSE(RectsOverlap(a, {{2.1, 0}, {1, 0.5}, 0}));
  // Corner-to-corner diagonal: the axis-aligned bounding boxes overlap, the rectangles do not.
  EXPECT_FALSE(RectsOverlap(a, {{1.8, 1.2}, {0.5, 0.5}, std::numbers::pi / 4}));
  EXPECT_NEAR(RectRectDistance(a, {{3, 0}, {1, 0.5}, 0}), 1.0, 1e-12);
  EXPECT_NEAR(RectCircleDistance(a, {0, 1.5}, 0.25), 0.75, 1e-12);
}

TEST(CollisionTest, PointInPolygonHandlesConcaveShapes) {
  const std::vector<Eigen::Vector2d> l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(PointInPolygon({0.5, 1.5}, l_shape));
  EXPECT_FALSE(PointInPolygon({1.5, 1.5}, l_shape));
}

TEST(CollisionTest, FootprintAgainstAWall) {
  nav::ChairModel chair;
  Scene scene;
  scene.boxes.push_back(WallBox({2.0, 0.0}, 4.0, std::numbers::pi / 2));  // along y at x = 2
  // Front edge at x = 0.535 + pose.x; the wall face at x = 1.94.
  EXPECT_FALSE(FootprintCollision(scene, {}, nav::Pose2(1.40, 0, 0), chair).has_value());
  const auto hit = FootprintCollision(scene, {}, nav::Pose2(1.41, 0, 0), chair);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->what, "wall");
  EXPECT_NEAR(FootprintClearance(scene, {}, nav::Pose2(1.0, 0, 0), chair), 0.405, 1e-9);
}

TEST(CollisionTest, RearWheelDriveShiftsTheFootprintForward) {
  nav::ChairModel rwd;
  rwd.footprint_center_x = 0.35;
  Scene scene;
  scene.boxes.push_back(WallBox({2.0, 0.0}, 4.0, std::numbers::pi / 2));
  EXPECT_TRUE(FootprintCollision(scene, {}, nav::Pose2(1.10, 0, 0), rwd).has_value());
  EXPECT_FALSE(FootprintCollision(scene, {}, nav::Pose2(1.10, 0, 0), nav::ChairModel{}));
}

TEST(CollisionTest, OnlySolidsInTheChairsHeightBandCount) {
  nav::ChairModel chair;
  Scene scene;
  scene.boxes.push_back(WallBox({0, 0}, 2.0, 0, 2.03, 2.4));  // a door header
  EXPECT_FALSE(FootprintCollision(scene, {}, nav::Pose2(), chair).has_value());
  scene.boxes.push_back(WallBox({0, 0}, 2.0, 0, 0.70, 0.74));  // a table top
  EXPECT_TRUE(FootprintCollision(scene, {}, nav::Pose2(), chair).has_value());
}

TEST(CollisionTest, PeopleAndHolesAreContacts) {
  nav::ChairModel chair;
  Scene scene;
  SolidCylinder person;
  person.center = {0.7, 0.0};
  person.radius = 0.2;
  person.z_top = 1.75;
  person.name = "visitor";
  person.hit_class = HitClass::kPerson;
  const auto hit = FootprintCollision(scene, {person}, nav::Pose2(), chair);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->what, "person visitor");

  scene.holes.push_back({{{1, -1}, {3, -1}, {3, 1}, {1, 1}}, 0.18});
  EXPECT_FALSE(FootprintCollision(scene, {}, nav::Pose2(0.4, 0, 0), chair).has_value());
  const auto drop = FootprintCollision(scene, {}, nav::Pose2(0.5, 0, 0), chair);
  ASSERT_TRUE(drop.has_value());
  EXPECT_EQ(drop->what, "floor hole");
}

}  // namespace
}  // namespace autochair::hw::sim
