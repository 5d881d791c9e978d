#include "hw/sim/camera/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/hw/sim/camera/camera_test_scenes.h"

namespace autochair::hw::sim {
namespace {

using testing::BoxSolid;
using testing::CylinderSolid;
using testing::WallSolid;

constexpr std::span<const Primitive> kNoDynamic{};

TEST(RayGeometryTest, RotatedBoxIsHitOnTheRightFace) {
  // A 2 x 1 m box rotated by 30 degrees; a ray along its own -x axis hits its +x face.
  const double yaw = M_PI / 6;
  const Primitive p = Primitive::FromBox(BoxSolid({1, 2}, {2, 1}, 0, 1, 0, Material::kPaint, yaw));
  const Eigen::Vector3d axis(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d o = Eigen::Vector3d(1, 2, 0.5) + 5 * axis;
  double t = 0;
  int face = -1;
  ASSERT_TRUE(Intersect(p, o, -axis, 0, 100, &t, &face));
  EXPECT_NEAR(t, 4.0, 1e-12);
  EXPECT_EQ(face, 1);
  EXPECT_TRUE(FaceNormal(p, face, o - t * axis).isApprox(axis));
  // The same ray, twice as long a direction: t halves.
  ASSERT_TRUE(Intersect(p, o, -2 * axis, 0, 100, &t, &face));
  EXPECT_NEAR(t, 2.0, 1e-12);
  // Beyond t_max, or starting inside: no hit.
  EXPECT_FALSE(Intersect(p, o, -axis, 0, 3.9, &t, &face));
  EXPECT_FALSE(Intersect(p, Eigen::Vector3d(1, 2, 0.5), axis, 0, 100, &t, &face));
  // From above onto the top face.
  ASSERT_TRUE(
      Intersect(p, Eigen::Vector3d(1.2, 2.1, 3), -Eigen::Vector3d::UnitZ(), 0, 100, &t, &face));
  EXPECT_NEAR(t, 2.0, 1e-12);
  EXPECT_EQ(face, kBoxFaceTop);
  // Passing over it.
  EXPECT_FALSE(
      Intersect(p, Eigen::Vector3d(-5, 2, 1.01), Eigen::Vector3d::UnitX(), 0, 100, &t, &face));
}

TEST(RayGeometryTest, CylinderSideAndCaps) {
  const Primitive p = Primitive::FromCylinder(CylinderSolid({0, 0}, 0.5, 0.2, 1.0, 0));
  double t = 0;
  int face = -1;
  ASSERT_TRUE(Intersect(p, {-3, 0, 0.5}, {1, 0, 0}, 0, 100, &t, &face));
  EXPECT_NEAR(t, 2.5, 1e-12);
  EXPECT_EQ(face, kCylinderSide);
  // Tangent-ish miss.
  EXPECT_FALSE(Intersect(p, {-3, 0.51, 0.5}, {1, 0, 0}, 0, 100, &t, &face));
  ASSERT_TRUE(Intersect(p, {0.1, 0.1, 3}, {0, 0, -1}, 0, 100, &t, &face));
  EXPECT_NEAR(t, 2.0, 1e-12);
  EXPECT_EQ(face, kCylinderTop);
  ASSERT_TRUE(Intersect(p, {0.1, -0.2, 0.0}, {0, 0, 1}, 0, 100, &t, &face));
  EXPECT_NEAR(t, 0.2, 1e-12);
  EXPECT_EQ(face, kCylinderBottom);
  // A slanted ray that passes over the side and enters through the top.
  ASSERT_TRUE(
      Intersect(p, {-0.8, 0, 1.5}, Eigen::Vector3d(1, 0, -1).normalized(), 0, 100, &t, &face));
  EXPECT_EQ(face, kCylinderTop);
  // A slanted ray under the bottom misses.
  EXPECT_FALSE(Intersect(p, {-3, 0, 0.1}, {1, 0, 0}, 0, 100, &t, &face));
  // From inside: no entering hit.
  EXPECT_FALSE(Intersect(p, {0, 0, 0.5}, {1, 0, 0}, 0, 100, &t, &face));
}

TEST(RayGeometryTest, FloorHoleLowerFloorAndSide) {
  const std::vector<PreparedHole> holes = PrepareHoles({{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.2}});
  FloorHit h;
  // Straight down into the hole: the lower floor.
  ASSERT_TRUE(IntersectFloor(holes, {0.5, 0.5, 1.0}, {0, 0, -1}, 0, 100, &h));
  EXPECT_EQ(h.part, FloorHit::Part::kLowerFloor);
  EXPECT_NEAR(h.t, 1.2, 1e-12);
  // Beside the hole: the floor.
  ASSERT_TRUE(IntersectFloor(holes, {1.5, 0.5, 1.0}, {0, 0, -1}, 0, 100, &h));
  EXPECT_EQ(h.part, FloorHit::Part::kFloor);
  EXPECT_NEAR(h.t, 1.0, 1e-12);
  // Shallow ray entering near the far edge: it meets the side x = 1 at z = -0.1.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, -1).normalized();
  ASSERT_TRUE(IntersectFloor(holes, {-0.1, 0.5, 1.0}, d, 0, 100, &h));
  EXPECT_EQ(h.part, FloorHit::Part::kHoleSide);
  EXPECT_EQ(h.edge, 1);  // from (1, 0) to (1, 1)
  const Eigen::Vector3d p = Eigen::Vector3d(-0.1, 0.5, 1.0) + h.t * d;
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.z(), -0.1, 1e-12);
  EXPECT_TRUE(HoleSideNormal(holes[0], h.edge, d).isApprox(Eigen::Vector3d(-1, 0, 0)));
  // Looking up: no floor.
  EXPECT_FALSE(IntersectFloor(holes, {0.5, 0.5, 1.0}, {0, 0, 1}, 0, 100, &h));
  // Non-convex polygon (an L): a ray into the notch is on the floor.
  const std::vector<PreparedHole> l_shape =
      PrepareHoles({{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 0.3}});
  ASSERT_TRUE(IntersectFloor(l_shape, {1.5, 1.5, 1.0}, {0, 0, -1}, 0, 100, &h));
  EXPECT_EQ(h.part, FloorHit::Part::kFloor);
  ASSERT_TRUE(IntersectFloor(l_shape, {0.5, 1.5, 1.0}, {0, 0, -1}, 0, 100, &h));
  EXPECT_EQ(h.part, FloorHit::Part::kLowerFloor);
}

TEST(PrimitiveGridTest, DiagonalWallCoversOnlyTheCellsItCrosses) {
  // A 14 m wall at 45 degrees: its bounding square holds 400 cells of 0.5 m, the wall only
  // a diagonal band of them.
  const std::vector<Primitive> prims{Primitive::FromBox(WallSolid({0, 0}, {10, 10}, 0)),
                                     Primitive::FromBox(WallSolid({0, 10}, {10, 10}, 1))};
  const PrimitiveGrid grid(prims, 0.5);
  EXPECT_LT(grid.entries(), 130u);
  EXPECT_GT(grid.entries(), 50u);
}

// A random clutter of thin walls, boxes and cylinders, all rotations.
std::vector<Primitive> RandomClutter(std::uint32_t seed, int count, Scene* scene) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0, 20), size(0.02, 3), yaw(-M_PI, M_PI), z(0, 2.5),
      r(0.02, 0.6);
  for (int i = 0; i < count; ++i) {
    const double z0 = z(rng) * 0.5;
    const double z1 = z0 + 0.05 + z(rng);
    if (i % 3 == 2) {
      scene->cylinders.push_back(CylinderSolid({pos(rng), pos(rng)}, r(rng), z0, z1, i));
    } else if (i % 3 == 1) {
      scene->boxes.push_back(WallSolid({pos(rng), pos(rng)}, {pos(rng), pos(rng)}, i));
    } else {
      scene->boxes.push_back(BoxSolid({pos(rng), pos(rng)}, {size(rng), size(rng)}, z0, z1, i,
                                      Material::kPaint, yaw(rng)));
    }
  }
  scene->holes.push_back({{{5, 5}, {7, 5}, {7, 6}, {5, 6}}, 0.2});
  std::vector<Primitive> all;
  for (const SolidBox& b : scene->boxes) all.push_back(Primitive::FromBox(b));
  for (const SolidCylinder& c : scene->cylinders) all.push_back(Primitive::FromCylinder(c));
  return all;
}

TEST(RayCasterTest, GridWalkFindsTheSameFirstHitAsBruteForce) {
  Scene scene;
  const std::vector<Primitive> all = RandomClutter(7, 300, &scene);
  for (double cell : {0.25, 0.5, 1.3}) {
    const RayCaster caster(scene, cell);
    const std::vector<PreparedHole> holes = PrepareHoles(scene.holes);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-2, 22), height(0.05, 2.8), dir(-1, 1);
    int hits = 0;
    for (int n = 0; n < 20000; ++n) {
      const Eigen::Vector3d o(pos(rng), pos(rng), height(rng));
      Eigen::Vector3d d(dir(rng), dir(rng), 0.4 * dir(rng));
      if (n % 10 == 0) d.z() = 0;  // some horizontal rays
      if (d.norm() < 1e-3) continue;
      d *= 0.5 + std::abs(dir(rng));  // not unit: t is in units of |d|
      const double t_max = 15.0;
      const RawHit g = caster.Cast(o, d, 0, t_max, {});
      // Brute force over every primitive and the floor.
      RawHit b;
      b.t = t_max;
      CastFloor(holes, o, d, 0, &b);
      for (const Primitive& p : all) {
        double t = 0;
        int face = 0;
        if (Intersect(p, o, d, 0, b.t, &t, &face)) {
          b.t = t;
          b.valid = true;
          b.primitive = &p;
        }
      }
      ASSERT_EQ(g.valid, b.valid) << "ray " << n << " cell " << cell;
      if (!g.valid) continue;
      ++hits;
      ASSERT_NEAR(g.t, b.t, 1e-9) << "ray " << n << " cell " << cell;
      if (b.primitive != nullptr) {
        // The same primitive, or one hit at exactly the same t (walls share their top height).
        ASSERT_NE(g.primitive, nullptr) << "ray " << n;
        double t = 0;
        int face = 0;
        ASSERT_TRUE(Intersect(*g.primitive, o, d, 0, t_max, &t, &face)) << "ray " << n;
        ASSERT_EQ(t, b.t) << "ray " << n;
      } else {
        ASSERT_EQ(g.primitive, nullptr) << "ray " << n;
      }
    }
    EXPECT_GT(hits, 10000);
  }
}

TEST(RayCasterTest, DynamicCylindersAreHitAndDescribed) {
  Scene scene;
  scene.boxes.push_back(WallSolid({5, -5}, {5, 5}, 0));
  const RayCaster caster(scene);
  const std::vector<Primitive> person{Primitive::FromCylinder(
      CylinderSolid({2, 0}, 0.25, 0, 1.75, 9, Material::kFabric, HitClass::kPerson))};
  const Eigen::Vector3d o(0, 0, 1), d(1, 0, 0);
  RawHit h = caster.Cast(o, d, 0, 10, person);
  ASSERT_TRUE(h.valid);
  SurfacePoint s = caster.Describe(h, o, d);
  EXPECT_EQ(s.hit_class, HitClass::kPerson);
  EXPECT_EQ(s.surface_id, 9);
  EXPECT_NEAR(s.point.x(), 1.75, 1e-12);
  EXPECT_TRUE(s.normal.isApprox(Eigen::Vector3d(-1, 0, 0)));
  h = caster.Cast(o, d, 0, 10, {});
  ASSERT_TRUE(h.valid);
  s = caster.Describe(h, o, d);
  EXPECT_EQ(s.hit_class, HitClass::kWall);
  EXPECT_NEAR(s.point.x(), 4.94, 1e-12);
  // Looking down: the floor, with its own surface id.
  h = caster.Cast(o, {0, 0, -1}, 0, 10, kNoDynamic);
  ASSERT_TRUE(h.valid);
  s = caster.Describe(h, o, {0, 0, -1});
  EXPECT_EQ(s.hit_class, HitClass::kFloor);
  EXPECT_EQ(s.surface_id, kFloorSurfaceId);
  // Nothing up there.
  EXPECT_FALSE(caster.Cast(o, {0, 0, 1}, 0, 10, {}).valid);
}

TEST(RayCasterTest, EmptySceneHasOnlyTheFloor) {
  const RayCaster caster(Scene{});
  EXPECT_TRUE(caster.grid().empty());
  const RawHit h = caster.Cast({0, 0, 1}, Eigen::Vector3d(1, 0, -1), 0, 10, {});
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.t, 1.0, 1e-12);
  EXPECT_FALSE(caster.Cast({0, 0, 1}, {1, 0, 0}, 0, 10, {}).valid);
}

}  // namespace
}  // namespace autochair::hw::sim
