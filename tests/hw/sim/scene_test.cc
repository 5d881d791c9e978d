#include "hw/sim/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace autochair::hw::sim {
namespace {

constexpr double kEps = 1e-9;

std::array<Eigen::Vector2d, 4> Corners(const SolidBox& b) {
  const Eigen::Vector2d ax(std::cos(b.yaw), std::sin(b.yaw));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d hx = ax * b.half_size.x(), hy = ay * b.half_size.y();
  return {b.center + hx + hy, b.center - hx + hy, b.center - hx - hy, b.center + hx - hy};
}

// A solid's corners in the door's frame: x along the opening from `left`, y along the normal.
struct DoorFrameExtent {
  double min_u, max_u, min_n, max_n;
};

DoorFrameExtent InDoorFrame(const SolidBox& b, const Door& door) {
  DoorFrameExtent e{1e9, -1e9, 1e9, -1e9};
  for (const Eigen::Vector2d& c : Corners(b)) {
    const double u = (c - door.left).dot(door.along());
    const double n = (c - door.left).dot(door.normal());
    e = {std::min(e.min_u, u), std::max(e.max_u, u), std::min(e.min_n, n), std::max(e.max_n, n)};
  }
  return e;
}

// A 0.9 m door in a wall along +x (normal +y), or turned by `yaw` about `left`.
Door MakeDoor(double yaw = 0.0) {
  Door d;
  d.name = "A";
  d.left = {1.0, 2.0};
  d.right = d.left + 0.9 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  return d;
}

Door WithLeaf(Door d, DoorLeaf::Hinge hinge, int side, double open_deg) {
  DoorLeaf leaf;
  leaf.hinge = hinge;
  leaf.side = side;
  leaf.open_deg = open_deg;
  d.leaf = leaf;
  return d;
}

const SolidBox* Find(const std::vector<SolidBox>& solids, const std::string& name) {
  for (const SolidBox& s : solids) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

TEST(DoorSolidsTest, AnOpeningGetsAHeaderFromHeaderHeightToTheWallTop) {
  const WorldDefaults defaults;
  const auto solids = DoorSolids(MakeDoor(), defaults, 7);
  ASSERT_EQ(solids.size(), 1u);
  const SolidBox& h = solids[0];
  EXPECT_EQ(h.name, "door A header");
  EXPECT_EQ(h.hit_class, HitClass::kWall);
  EXPECT_EQ(h.surface_id, 7);
  EXPECT_TRUE(h.center.isApprox(Eigen::Vector2d(1.45, 2.0)));
  EXPECT_NEAR(h.half_size.x(), 0.45, kEps);
  EXPECT_NEAR(h.half_size.y(), defaults.wall_thickness / 2, kEps);
  EXPECT_DOUBLE_EQ(h.z_bottom, 2.03);
  EXPECT_DOUBLE_EQ(h.z_top, defaults.wall_height);
}

TEST(DoorSolidsTest, NoHeaderWhenTheOpeningReachesTheWallTop) {
  Door d = MakeDoor();
  d.header_height = 2.4;
  EXPECT_TRUE(DoorSolids(d, WorldDefaults{}, 0).empty());
}

TEST(DoorSolidsTest, JambsStandOutsideTheOpeningCentredOnTheWallLine) {
  Door d = MakeDoor();
  d.jambs = DoorJambs{0.14, 0.04};
  const auto solids = DoorSolids(d, WorldDefaults{}, 0);
  ASSERT_EQ(solids.size(), 3u);
  const SolidBox* left = Find(solids, "door A left jamb");
  const SolidBox* right = Find(solids, "door A right jamb");
  ASSERT_TRUE(left && right);
  EXPECT_TRUE(left->center.isApprox(Eigen::Vector2d(0.98, 2.0)));
  EXPECT_TRUE(right->center.isApprox(Eigen::Vector2d(1.92, 2.0)));
  for (const SolidBox* j : {left, right}) {
    const DoorFrameExtent e = InDoorFrame(*j, d);
    EXPECT_NEAR(e.max_n - e.min_n, 0.14, kEps);  // depth across the wall
    EXPECT_NEAR(e.max_u - e.min_u, 0.04, kEps);  // width along it
    EXPECT_NEAR(e.max_n, 0.07, kEps);
    EXPECT_TRUE(e.max_u <= kEps || e.min_u >= 0.9 - kEps) << j->name << " is in the opening";
    EXPECT_DOUBLE_EQ(j->z_bottom, 0.0);
    EXPECT_DOUBLE_EQ(j->z_top, 2.4);
  }
  // The header spans the jambs too.
  EXPECT_NEAR(Find(solids, "door A header")->half_size.x(), 0.49, kEps);
}

TEST(DoorSolidsTest, LeafOpenNinetyLeftIntoPlusLiesAlongTheNormalAtTheLeftEdge) {
  const Door d = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kLeft, +1, 90);
  const auto solids = DoorSolids(d, WorldDefaults{}, 0);
  const SolidBox* leaf = Find(solids, "door A leaf");
  ASSERT_NE(leaf, nullptr);
  EXPECT_EQ(leaf->hit_class, HitClass::kDoorLeaf);
  EXPECT_EQ(leaf->material, Material::kWood);
  const DoorFrameExtent e = InDoorFrame(*leaf, d);
  EXPECT_NEAR(e.max_u, 0.0, kEps);    // its inner face on the hinge edge's line ...
  EXPECT_NEAR(e.min_u, -0.04, kEps);  // ... and its thickness outside the opening
  EXPECT_NEAR(e.min_n, 0.0, kEps);
  EXPECT_NEAR(e.max_n, 0.9, kEps);  // as long as the opening is wide, into side +
  EXPECT_DOUBLE_EQ(leaf->z_bottom, 0.01);
  EXPECT_DOUBLE_EQ(leaf->z_top, d.header_height);
}

TEST(DoorSolidsTest, LeafOpenNinetyRightIntoMinusLiesAtTheRightEdge) {
  const Door d = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kRight, -1, 90);
  const DoorFrameExtent e = InDoorFrame(*Find(DoorSolids(d, {}, 0), "door A leaf"), d);
  EXPECT_NEAR(e.min_u, 0.9, kEps);
  EXPECT_NEAR(e.max_u, 0.94, kEps);
  EXPECT_NEAR(e.min_n, -0.9, kEps);
  EXPECT_NEAR(e.max_n, 0.0, kEps);
}

TEST(DoorSolidsTest, AClosedLeafSpansTheOpening) {
  for (int side : {+1, -1}) {
    const Door d = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kLeft, side, 0);
    const DoorFrameExtent e = InDoorFrame(*Find(DoorSolids(d, {}, 0), "door A leaf"), d);
    EXPECT_NEAR(e.min_u, 0.0, kEps);
    EXPECT_NEAR(e.max_u, 0.9, kEps);
    // The leaf sits on the face of the wall line on the side it would open into.
    EXPECT_NEAR(side > 0 ? e.min_n : -e.max_n, 0.0, kEps);
    EXPECT_NEAR(e.max_n - e.min_n, 0.04, kEps);
  }
}

// The strip the chair drives through: the clear opening extended 2 m to each side.
bool IntrudesIntoTheOpening(const DoorFrameExtent& e, double width) {
  return e.max_u > kEps && e.min_u < width - kEps && e.max_n > -2.0 && e.min_n < 2.0;
}

TEST(DoorSolidsTest, LeavesOpenNinetyOrMoreNeverIntrudeIntoTheOpening) {
  for (double yaw : {0.0, 0.7, -2.5}) {  // turned doors too: the geometry is in the door frame
    for (auto hinge : {DoorLeaf::Hinge::kLeft, DoorLeaf::Hinge::kRight}) {
      for (int side : {+1, -1}) {
        for (double deg : {90.0, 110.0, 180.0}) {
          const Door d = WithLeaf(MakeDoor(yaw), hinge, side, deg);
          const DoorFrameExtent e = InDoorFrame(*Find(DoorSolids(d, {}, 0), "door A leaf"), d);
          EXPECT_FALSE(IntrudesIntoTheOpening(e, 0.9))
              << "yaw " << yaw << " side " << side << " open " << deg;
          // It opens into the side it was asked to (at 180 degrees it lies on the wall line).
          if (deg < 180) {
            EXPECT_GT(side * (e.min_n + e.max_n), 0.0);
          }
        }
      }
    }
  }
}

TEST(DoorSolidsTest, ALeafAjarAtFortyFiveSweepsOverTheApproach) {
  // Documented behaviour the door benchmark relies on: the clear width at the wall line is
  // unchanged, but a half-open leaf blocks part of the approach on its side.
  const Door d = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kLeft, +1, 45);
  const auto solids = DoorSolids(d, {}, 0);
  const DoorFrameExtent e = InDoorFrame(*Find(solids, "door A leaf"), d);
  EXPECT_TRUE(IntrudesIntoTheOpening(e, 0.9));
  EXPECT_NEAR(e.max_n, 0.9 * std::sin(std::numbers::pi / 4) + 0.04 * std::cos(std::numbers::pi / 4),
              kEps);
  EXPECT_NEAR(e.min_u, -0.04 * std::sin(std::numbers::pi / 4), kEps);
}

TEST(DoorSolidsTest, PartsUseTheWorldDefaultsAndTheLeafItsOwnMaterial) {
  WorldDefaults defaults;
  defaults.material = Material::kPlain;
  defaults.wall_height = 3.0;
  defaults.wall_thickness = 0.2;
  Door d = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kLeft, +1, 90);
  d.leaf->material = Material::kGlass;
  d.jambs = DoorJambs{};
  const auto solids = DoorSolids(d, defaults, 3);
  ASSERT_EQ(solids.size(), 4u);
  for (std::size_t i = 0; i < solids.size(); ++i) {
    EXPECT_EQ(solids[i].surface_id, 3 + static_cast<int>(i));
  }
  const SolidBox* header = Find(solids, "door A header");
  EXPECT_EQ(header->material, Material::kPlain);
  EXPECT_NEAR(header->half_size.y(), 0.1, kEps);
  EXPECT_DOUBLE_EQ(header->z_top, 3.0);
  EXPECT_EQ(Find(solids, "door A left jamb")->material, Material::kPlain);
  EXPECT_EQ(Find(solids, "door A leaf")->material, Material::kGlass);
}

World SmallWorld() {
  World w;
  w.walls.push_back({{0, 0}, {4, 0}, 0.12, 0.0, 2.4, Material::kPaint});
  w.walls.push_back({{4, 0}, {4, 3}, 0.2, 0.5, 2.0, Material::kGlass});
  w.walls.push_back({{1, 1}, {1, 1}, 0.12, 0.0, 2.4, Material::kPaint});  // no length: no solid
  Box shelf;
  shelf.center = {2, 1};
  shelf.size = {0.8, 0.4};
  shelf.z_top = 1.8;
  shelf.yaw = 0.3;
  shelf.name = "bookshelf";
  w.boxes.push_back(shelf);
  w.boxes.push_back(Box{});  // unnamed
  Door a = WithLeaf(MakeDoor(), DoorLeaf::Hinge::kLeft, +1, 90);
  a.jambs = DoorJambs{};
  w.doors.push_back(a);
  Door b = MakeDoor();
  b.name = "B";
  w.doors.push_back(b);
  Cylinder leg;
  leg.radius = 0.02;
  leg.z_top = 0.7;
  leg.name = "table leg";
  w.cylinders.push_back(leg);
  w.cylinders.push_back(Cylinder{});
  w.floor.material = Material::kWood;
  w.floor.holes.push_back({{{6, 0}, {7, 0}, {7, 1}}, 0.18});
  w.people.push_back(Person{});  // people move: not part of the static scene
  return w;
}

TEST(BuildSceneTest, CountsTheSolidsOfEveryPrimitive) {
  const Scene scene = BuildScene(SmallWorld());
  // 2 walls with a length + 2 boxes + door A (header, 2 jambs, leaf) + door B (header).
  EXPECT_EQ(scene.boxes.size(), 2u + 2u + 4u + 1u);
  EXPECT_EQ(scene.cylinders.size(), 2u);
  EXPECT_EQ(scene.floor_material, Material::kWood);
  ASSERT_EQ(scene.holes.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.holes[0].depth, 0.18);
}

TEST(BuildSceneTest, NamesClassesAndSurfaceIdsAreStable) {
  const Scene scene = BuildScene(SmallWorld());
  std::vector<std::string> names;
  std::vector<int> ids;
  for (const SolidBox& b : scene.boxes) {
    names.push_back(b.name);
    ids.push_back(b.surface_id);
  }
  for (const SolidCylinder& c : scene.cylinders) {
    names.push_back(c.name);
    ids.push_back(c.surface_id);
  }
  EXPECT_THAT(names,
              ::testing::ElementsAre("wall 0", "wall 1", "bookshelf", "box 1", "door A header",
                                     "door A left jamb", "door A right jamb", "door A leaf",
                                     "door B header", "table leg", "cylinder 1"));
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], static_cast<int>(i));
  EXPECT_EQ(scene.boxes[0].hit_class, HitClass::kWall);
  EXPECT_EQ(scene.boxes[2].hit_class, HitClass::kBox);
  EXPECT_EQ(scene.boxes[7].hit_class, HitClass::kDoorLeaf);
  EXPECT_EQ(scene.cylinders[0].hit_class, HitClass::kCylinder);
}

TEST(BuildSceneTest, WallsBecomeBoxesAlongTheirSegment) {
  const Scene scene = BuildScene(SmallWorld());
  const SolidBox& w1 = scene.boxes[1];
  EXPECT_TRUE(w1.center.isApprox(Eigen::Vector2d(4, 1.5)));
  EXPECT_NEAR(w1.half_size.x(), 1.5, kEps);
  EXPECT_NEAR(w1.half_size.y(), 0.1, kEps);
  EXPECT_NEAR(w1.yaw, std::numbers::pi / 2, kEps);
  EXPECT_DOUBLE_EQ(w1.z_bottom, 0.5);
  EXPECT_DOUBLE_EQ(w1.z_top, 2.0);
  EXPECT_EQ(w1.material, Material::kGlass);
  const SolidBox& shelf = scene.boxes[2];
  EXPECT_TRUE(shelf.half_size.isApprox(Eigen::Vector2d(0.4, 0.2)));
  EXPECT_DOUBLE_EQ(shelf.yaw, 0.3);
  EXPECT_DOUBLE_EQ(shelf.z_top, 1.8);
}

}  // namespace
}  // namespace autochair::hw::sim
