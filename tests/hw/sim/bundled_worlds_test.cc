#include "hw/sim/bundled_worlds.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>

#include "hw/sim/scene.h"
#include "hw/sim/world_loader.h"
#include "nav/core/angle.h"
#include "nav/core/chair_model.h"

namespace autochair::hw::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const nav::ChairModel kChair;         // the ADA reference chair the worlds are drawn for
constexpr double kGoalMargin = 0.10;  // m the footprint must clear at every start and goal

World Bundled(const std::string& name) {
  auto w = LoadBundledWorld(name);
  EXPECT_TRUE(w.ok()) << w.status().ToString();
  return w.ok() ? std::move(w).value() : World{};
}

// ---- Plane geometry, just enough to check footprints against solids. ----

struct Rect {
  Eigen::Vector2d center;
  Eigen::Vector2d half;  // half sizes along its own axes, m
  double yaw;
};

Rect RectOf(const SolidBox& b) { return {b.center, b.half_size, b.yaw}; }

// The chair's footprint with its base frame at `pose`, grown by `margin_m` on every side.
Rect Footprint(const nav::Pose2& pose, double margin_m) {
  return {pose * Eigen::Vector2d(kChair.footprint_center_x, 0),
          {kChair.length / 2 + margin_m, kChair.width / 2 + margin_m},
          pose.yaw()};
}

// A segment as a rectangle of no width, so that Overlap() tests it too.
Rect SegmentRect(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  return {0.5 * (a + b), {d.norm() / 2, 0.0}, std::atan2(d.y(), d.x())};
}

std::array<Eigen::Vector2d, 4> Corners(const Rect& r) {
  const Eigen::Vector2d ax(std::cos(r.yaw), std::sin(r.yaw));
  const Eigen::Vector2d hx = ax * r.half.x();
  const Eigen::Vector2d hy = Eigen::Vector2d(-ax.y(), ax.x()) * r.half.y();
  return {r.center + hx + hy, r.center - hx + hy, r.center - hx - hy, r.center + hx - hy};
}

// Distance from p to the rectangle, 0 inside it.
double Distance(const Rect& r, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - r.center;
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return (local.cwiseAbs() - r.half).cwiseMax(0.0).norm();
}

// The interval a rectangle covers along a unit axis.
std::pair<double, double> Project(const Rect& r, const Eigen::Vector2d& axis) {
  double lo = 1e18, hi = -1e18;
  for (const Eigen::Vector2d& p : Corners(r)) {
    lo = std::min(lo, p.dot(axis));
    hi = std::max(hi, p.dot(axis));
  }
  return {lo, hi};
}

// Separating-axis test: true when the two rectangles overlap by more than a touch.
bool Overlap(const Rect& a, const Rect& b) {
  for (double yaw : {a.yaw, a.yaw + std::numbers::pi / 2, b.yaw, b.yaw + std::numbers::pi / 2}) {
    const Eigen::Vector2d axis(std::cos(yaw), std::sin(yaw));
    const auto [amin, amax] = Project(a, axis);
    const auto [bmin, bmax] = Project(b, axis);
    if (amax <= bmin + 1e-9 || bmax <= amin + 1e-9) return false;
  }
  return true;
}

bool InPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside;
}

bool Overlap(const Rect& r, const FloorHole& hole) {
  for (const auto& c : Corners(r)) {
    if (InPolygon(hole.polygon, c)) return true;
  }
  for (std::size_t i = 0; i < hole.polygon.size(); ++i) {
    const auto& a = hole.polygon[i];
    const auto& b = hole.polygon[(i + 1) % hole.polygon.size()];
    if (Overlap(r, SegmentRect(a, b))) return true;
  }
  return false;
}

// What the chair (and its rider) can touch: solids between the floor and its top.
bool InChairHeight(double z_bottom, double z_top) {
  return z_bottom < kChair.height && z_top > 0.0;
}

// The names of everything the rectangle overlaps: solids within chair height and floor holes.
std::vector<std::string> Contacts(const Scene& scene, const Rect& fp) {
  std::vector<std::string> out;
  for (const SolidBox& b : scene.boxes) {
    if (InChairHeight(b.z_bottom, b.z_top) && Overlap(fp, RectOf(b))) out.push_back(b.name);
  }
  for (const SolidCylinder& c : scene.cylinders) {
    if (InChairHeight(c.z_bottom, c.z_top) && Distance(fp, c.center) < c.radius) {
      out.push_back(c.name);
    }
  }
  for (const FloorHole& h : scene.holes) {
    if (Overlap(fp, h)) out.push_back("floor hole");
  }
  return out;
}

// The starts the door benchmark generates for a door without door_trials (world-format.md):
// 5 per side, the i-th distance, lateral offset and heading offset going together.
std::vector<nav::Pose2> GeneratedDoorStarts(const Door& d) {
  constexpr double kDistance[] = {1.0, 1.5, 2.0, 2.5, 3.0};
  constexpr double kLateral[] = {0.0, 0.4, -0.4, 0.7, -0.7};
  constexpr double kHeadingDeg[] = {0.0, 20.0, -20.0, 30.0, -30.0};
  std::vector<nav::Pose2> out;
  for (int side : {+1, -1}) {
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d p =
          d.center() + side * kDistance[i] * d.normal() + kLateral[i] * d.along();
      const Eigen::Vector2d to_door = d.center() - p;
      out.emplace_back(p.x(), p.y(),
                       std::atan2(to_door.y(), to_door.x()) + nav::DegToRad(kHeadingDeg[i]));
    }
  }
  return out;
}

// Free distance from `from` along unit `dir` before a solid within chair height, in 1 cm steps.
double FreeRun(const Scene& scene, const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
               double max_m) {
  for (double s = 0.0; s < max_m; s += 0.01) {
    const Eigen::Vector2d p = from + s * dir;
    for (const SolidBox& b : scene.boxes) {
      if (InChairHeight(b.z_bottom, b.z_top) && Distance(RectOf(b), p) == 0.0) return s;
    }
    for (const SolidCylinder& c : scene.cylinders) {
      if (InChairHeight(c.z_bottom, c.z_top) && (p - c.center).norm() < c.radius) return s;
    }
  }
  return max_m;
}

// A 5 cm grid over the scene with the cells within `inflate_m` of a counted solid blocked, for
// flood-fill reachability: grown by half the chair's width, a cell is free only if a disc as wide
// as the chair fits there, a necessary condition for the chair to get there.
class Raster {
 public:
  static constexpr double kCell = 0.05;

  Raster(const Scene& scene, double inflate_m, const std::function<bool(const SolidBox&)>& counts,
         bool holes_block) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const SolidBox& b : scene.boxes) {
      for (const auto& c : Corners(RectOf(b))) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
    }
    origin_ = lo - Eigen::Vector2d(1.0, 1.0);
    nx_ = static_cast<int>((hi.x() - origin_.x() + 1.0) / kCell) + 1;
    ny_ = static_cast<int>((hi.y() - origin_.y() + 1.0) / kCell) + 1;
    blocked_.assign(static_cast<std::size_t>(nx_) * ny_, false);
    for (const SolidBox& b : scene.boxes) {
      if (!counts(b)) continue;
      const Rect r = RectOf(b);
      Mark(r.center, r.half.norm() + inflate_m,
           [&](const Eigen::Vector2d& p) { return Distance(r, p) <= inflate_m; });
    }
    for (const SolidCylinder& c : scene.cylinders) {
      if (!InChairHeight(c.z_bottom, c.z_top)) continue;
      Mark(c.center, c.radius + inflate_m,
           [&](const Eigen::Vector2d& p) { return (p - c.center).norm() <= c.radius + inflate_m; });
    }
    if (!holes_block) return;
    for (const FloorHole& h : scene.holes) {
      for (int i = 0; i < nx_; ++i) {
        for (int j = 0; j < ny_; ++j) {
          if (InPolygon(h.polygon, Center(i, j))) blocked_[Index(i, j)] = true;
        }
      }
    }
  }

  // The cells reachable from p through free cells, 4-connected; empty if p's cell is blocked.
  std::vector<bool> Flood(const Eigen::Vector2d& p) const {
    std::vector<bool> seen(blocked_.size(), false);
    const auto [i0, j0] = CellOf(p);
    if (blocked_[Index(i0, j0)]) return {};
    std::deque<std::pair<int, int>> queue{{i0, j0}};
    seen[Index(i0, j0)] = true;
    while (!queue.empty()) {
      const auto [i, j] = queue.front();
      queue.pop_front();
      constexpr std::array<std::pair<int, int>, 4> kSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
      for (const auto& [di, dj] : kSteps) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
        if (blocked_[Index(a, b)] || seen[Index(a, b)]) continue;
        seen[Index(a, b)] = true;
        queue.emplace_back(a, b);
      }
    }
    return seen;
  }

  bool Contains(const std::vector<bool>& region, const Eigen::Vector2d& p) const {
    return !region.empty() && region[Index(CellOf(p).first, CellOf(p).second)];
  }

  // True when the region reaches the grid's edge, 1 m outside every wall: it is not enclosed.
  bool TouchesTheEdge(const std::vector<bool>& region) const {
    for (int i = 0; i < nx_; ++i) {
      if (region[Index(i, 0)] || region[Index(i, ny_ - 1)]) return true;
    }
    for (int j = 0; j < ny_; ++j) {
      if (region[Index(0, j)] || region[Index(nx_ - 1, j)]) return true;
    }
    return false;
  }

 private:
  std::size_t Index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  Eigen::Vector2d Center(int i, int j) const {
    return origin_ + kCell * Eigen::Vector2d(i + 0.5, j + 0.5);
  }
  std::pair<int, int> CellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin_) / kCell;
    return {std::clamp(static_cast<int>(q.x()), 0, nx_ - 1),
            std::clamp(static_cast<int>(q.y()), 0, ny_ - 1)};
  }
  void Mark(const Eigen::Vector2d& c, double reach,
            const std::function<bool(const Eigen::Vector2d&)>& in) {
    const auto [i0, j0] = CellOf(c - Eigen::Vector2d(reach, reach));
    const auto [i1, j1] = CellOf(c + Eigen::Vector2d(reach, reach));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        if (in(Center(i, j))) blocked_[Index(i, j)] = true;
      }
    }
  }

  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<bool> blocked_;
};

// ---- Every bundled world. ----

TEST(BundledWorldsTest, NamesAreTheFilesWithoutExtension) {
  EXPECT_THAT(BundledWorldNames(), ElementsAre("apartment", "doors", "office"));
}

class EveryBundledWorld : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Worlds, EveryBundledWorld,
                         ::testing::Values("apartment", "doors", "office"));

TEST_P(EveryBundledWorld, LoadsWithItsName) {
  auto w = LoadBundledWorld(GetParam());
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, GetParam());
  EXPECT_FALSE(w->description.empty());
  EXPECT_FALSE(w->walls.empty());
  EXPECT_FALSE(w->doors.empty());
  EXPECT_FALSE(w->starts.empty());
  EXPECT_FALSE(w->goals.empty());
}

TEST_P(EveryBundledWorld, IsTheFileInTheSourceTree) {
  auto bundled = LoadBundledWorld(GetParam());
  auto file =
      LoadWorld(std::string(AUTOCHAIR_SOURCE_DIR) + "/hw/sim/worlds/" + GetParam() + ".json");
  ASSERT_TRUE(bundled.ok() && file.ok()) << file.status().ToString();
  EXPECT_EQ(bundled->walls.size(), file->walls.size());
  EXPECT_EQ(bundled->boxes.size(), file->boxes.size());
  EXPECT_EQ(bundled->doors.size(), file->doors.size());
}

TEST_P(EveryBundledWorld, StartsAndGoalsLeaveTheFootprintTenCentimetresToSpare) {
  const World w = Bundled(GetParam());
  const Scene scene = BuildScene(w);
  for (const auto* list : {&w.starts, &w.goals}) {
    for (const NamedPose& p : *list) {
      EXPECT_THAT(Contacts(scene, Footprint(p.pose, kGoalMargin)), IsEmpty())
          << GetParam() << ": " << p.name;
    }
  }
}

TEST_P(EveryBundledWorld, DoorTrialStartsTouchNothing) {
  const World w = Bundled(GetParam());
  const Scene scene = BuildScene(w);
  for (const DoorTrial& t : w.door_trials) {
    EXPECT_THAT(Contacts(scene, Footprint(t.start, 0.0)), IsEmpty()) << "trial of " << t.door;
    // Facing the door it is to go through, within 30 degrees.
    const Eigen::Vector2d to_door = w.FindDoor(t.door)->center() - t.start.translation();
    EXPECT_LT(std::abs(nav::NormalizeAngle(std::atan2(to_door.y(), to_door.x()) - t.start.yaw())),
              nav::DegToRad(30.0))
        << t.door;
  }
}

TEST_P(EveryBundledWorld, EveryGoalIsReachableFromEveryStart) {
  const World w = Bundled(GetParam());
  const Raster raster(
      BuildScene(w), kChair.width / 2,
      [](const SolidBox& b) { return InChairHeight(b.z_bottom, b.z_top); }, true);
  if (GetParam() == "doors") {
    // Bays are closed: each start reaches the goal beyond its own door.
    for (std::size_t i = 0; i < w.starts.size(); ++i) {
      EXPECT_TRUE(raster.Contains(raster.Flood(w.starts[i].pose.translation()),
                                  w.goals[i].pose.translation()))
          << w.starts[i].name << " -> " << w.goals[i].name;
    }
    return;
  }
  for (const NamedPose& s : w.starts) {
    const auto region = raster.Flood(s.pose.translation());
    for (const NamedPose& g : w.goals) {
      EXPECT_TRUE(raster.Contains(region, g.pose.translation())) << s.name << " -> " << g.name;
    }
  }
}

TEST_P(EveryBundledWorld, TablesStandOnFourLegs) {
  // Every "<x> top" box is a table top with four "<x> leg N" cylinders under it, up to it.
  const World w = Bundled(GetParam());
  for (const Box& top : w.boxes) {
    if (!top.name.ends_with(" top")) continue;
    const std::string legs = top.name.substr(0, top.name.size() - 3) + "leg ";
    int count = 0;
    for (const Cylinder& c : w.cylinders) {
      if (!c.name.starts_with(legs)) continue;
      ++count;
      EXPECT_EQ(Distance({top.center, top.size / 2, top.yaw}, c.center), 0.0) << c.name;
      EXPECT_DOUBLE_EQ(c.z_bottom, 0.0) << c.name;
      EXPECT_NEAR(c.z_top, top.z_bottom, 1e-9) << c.name;
    }
    EXPECT_EQ(count, 4) << top.name;
  }
}

TEST_P(EveryBundledWorld, PeopleWalkInFreeSpace) {
  const World w = Bundled(GetParam());
  const Scene scene = BuildScene(w);
  for (const Person& person : w.people) {
    for (double t = 0.0; t < 120.0; t += 0.25) {
      const Eigen::Vector2d p = PersonPosition(person, t);
      for (const SolidBox& b : scene.boxes) {
        if (b.z_bottom < person.height && b.z_top > 0) {
          ASSERT_GE(Distance(RectOf(b), p), person.radius) << person.name << " hits " << b.name;
        }
      }
      for (const SolidCylinder& c : scene.cylinders) {
        ASSERT_GE((p - c.center).norm(), c.radius + person.radius)
            << person.name << " hits " << c.name;
      }
      for (const NamedPose& s : w.starts) {
        // At rest on a start, the chair is not in anyone's way.
        ASSERT_GE(Distance(Footprint(s.pose, 0.0), p), person.radius)
            << person.name << " walks through start " << s.name << " at t = " << t;
      }
    }
  }
}

// ---- The door set. ----

class DoorSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = Bundled("doors");
    scene_ = BuildScene(world_);
    floor_ = scene_;
    std::erase_if(floor_.boxes,
                  [](const SolidBox& b) { return b.hit_class == HitClass::kDoorLeaf; });
  }
  World world_;
  Scene scene_;
  Scene floor_;  // the scene without the doors' own leaves
};

TEST_F(DoorSetTest, HasTwentyDistinctDoorsNoNarrowerThanTheAdaMinimum) {
  ASSERT_EQ(world_.doors.size(), 20u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < world_.doors.size(); ++i) {
    const Door& d = world_.doors[i];
    names.insert(d.name);
    const std::string prefix = (i < 9 ? "D0" : "D") + std::to_string(i + 1) + "-";
    EXPECT_TRUE(d.name.starts_with(prefix)) << d.name;
    EXPECT_GE(d.width(), 0.81 - 1e-9) << d.name;
    EXPECT_LE(d.width(), 1.8 + 1e-9) << d.name;
  }
  EXPECT_EQ(names.size(), 20u);
  EXPECT_TRUE(world_.door_trials.empty());  // the benchmark generates them
}

TEST_F(DoorSetTest, CoversThePapersDoorKinds) {
  std::set<std::string> leaves;  // "left 90 +"
  int openings = 0, with_jambs = 0, narrow = 0;
  for (const Door& d : world_.doors) {
    if (!d.leaf) ++openings;
    if (d.jambs) ++with_jambs;
    if (d.width() < 0.86) ++narrow;
    if (d.leaf) {
      leaves.insert(std::string(d.leaf->hinge == DoorLeaf::Hinge::kLeft ? "left " : "right ") +
                    std::to_string(static_cast<int>(d.leaf->open_deg)) +
                    (d.leaf->side > 0 ? " +" : " -"));
    }
  }
  EXPECT_GE(openings, 4);  // plain doorways, hall entrances, the double doorways
  EXPECT_GT(with_jambs, 0);
  EXPECT_LT(with_jambs, 20);
  EXPECT_GE(narrow, 2);
  for (const char* kind : {"left 45 +", "left 90 +", "left 110 -", "left 90 -", "right 45 -",
                           "right 90 -", "right 110 +", "right 90 +"}) {
    EXPECT_TRUE(leaves.count(kind)) << kind;
  }
  int double_leaves = 0;
  for (const Box& b : world_.boxes) double_leaves += b.name.ends_with(" leaf");
  EXPECT_EQ(double_leaves, 4);  // two double doorways
}

TEST_F(DoorSetTest, ClutterStandsNearItsDoor) {
  constexpr std::array<std::pair<const char*, const char*>, 3> kClutter{
      {{"D17 bookshelf", "D17-"}, {"D18 coat rack", "D18-"}, {"D19 coffee table top", "D19-"}}};
  for (const auto& [what, door] : kClutter) {
    const Door* d = nullptr;
    for (const Door& x : world_.doors) {
      if (x.name.starts_with(door)) d = &x;
    }
    ASSERT_NE(d, nullptr);
    Eigen::Vector2d at = Eigen::Vector2d::Constant(1e9);
    for (const Box& b : world_.boxes) {
      if (b.name == what) at = b.center;
    }
    for (const Cylinder& c : world_.cylinders) {
      if (c.name == what) at = c.center;
    }
    EXPECT_LT((at - d->center()).norm(), 2.5) << what;
  }
}

TEST_F(DoorSetTest, TheKickPlateLiesOnTheLeafsOuterFace) {
  const Box* plate = nullptr;
  for (const Box& b : world_.boxes) {
    if (b.name.ends_with("kick plate")) plate = &b;
  }
  ASSERT_NE(plate, nullptr);
  EXPECT_EQ(plate->material, Material::kMetal);
  EXPECT_DOUBLE_EQ(plate->z_bottom, 0.0);
  EXPECT_DOUBLE_EQ(plate->z_top, 0.3);
  const std::string door_name = "door " + plate->name.substr(0, 3);  // "door D12"
  const SolidBox* leaf = nullptr;
  for (const SolidBox& b : scene_.boxes) {
    if (b.name.starts_with(door_name) && b.hit_class == HitClass::kDoorLeaf) leaf = &b;
  }
  ASSERT_NE(leaf, nullptr);
  const Rect plate_rect{plate->center, plate->size / 2, plate->yaw};
  Rect grown = RectOf(*leaf);
  grown.half.y() += 0.001;
  EXPECT_FALSE(Overlap(plate_rect, RectOf(*leaf)));  // on the face, not in the leaf
  EXPECT_TRUE(Overlap(plate_rect, grown));           // but touching it
  EXPECT_NEAR(std::sin(plate->yaw - leaf->yaw), 0.0, 1e-3);
  EXPECT_LT(plate->size.x(), 2 * leaf->half_size.x());
}

TEST_F(DoorSetTest, EachDoorHasWallBesideItAndClearFloorBeforeAndBehind) {
  std::vector<Rect> walls;
  for (const SolidBox& b : scene_.boxes) {
    if (b.hit_class == HitClass::kWall && b.z_bottom <= 0.0) walls.push_back(RectOf(b));
  }
  const auto in_wall = [&](const Eigen::Vector2d& p) {
    return std::any_of(walls.begin(), walls.end(),
                       [&](const Rect& r) { return Distance(r, p) == 0; });
  };
  for (const Door& d : world_.doors) {
    // 2.5 m of wall each side of the opening, on the door's line.
    for (double s = 0.05; s <= 2.5; s += 0.05) {
      EXPECT_TRUE(in_wall(d.left - s * d.along())) << d.name << ": no wall " << s << " m left";
      EXPECT_TRUE(in_wall(d.right + s * d.along())) << d.name << ": no wall " << s << " m right";
    }
    // 4 m of floor on both sides, straight out from the door (over which a leaf ajar may
    // swing: the leaf is the door, not clutter).
    for (int side : {+1, -1}) {
      const Eigen::Vector2d dir = side * d.normal();
      EXPECT_GE(FreeRun(floor_, d.center() + 0.1 * dir, dir, 4.0), 4.0)
          << d.name << " side " << side;
    }
  }
}

TEST_F(DoorSetTest, BaysAreEnclosedAndSeeNoOtherDoor) {
  // Walls standing on the floor: not the headers over the openings.
  const Raster walls(
      scene_, 0.0,
      [](const SolidBox& b) { return b.hit_class == HitClass::kWall && b.z_bottom <= 0.0; }, false);
  for (std::size_t i = 0; i < world_.doors.size(); ++i) {
    const Door& d = world_.doors[i];
    const auto bay = walls.Flood(d.center() + 2.0 * d.normal());
    EXPECT_FALSE(walls.TouchesTheEdge(bay)) << d.name << "'s bay is open";
    EXPECT_TRUE(walls.Contains(bay, d.center() - 2.0 * d.normal())) << d.name;
    for (std::size_t j = 0; j < world_.doors.size(); ++j) {
      if (j == i) continue;
      EXPECT_FALSE(walls.Contains(bay, world_.doors[j].center()))
          << d.name << " shares a bay with " << world_.doors[j].name;
    }
  }
}

TEST_F(DoorSetTest, MostGeneratedStartsAreFree) {
  int free = 0, total = 0;
  for (const Door& d : world_.doors) {
    int door_free = 0;
    for (const nav::Pose2& start : GeneratedDoorStarts(d)) {
      door_free += Contacts(scene_, Footprint(start, 0.0)).empty();
      ++total;
    }
    EXPECT_GE(door_free, 8) << d.name;
    free += door_free;
  }
  EXPECT_GE(free, 0.95 * total);
}

TEST_F(DoorSetTest, StartsAndGoalsPairUpAcrossEachDoor) {
  ASSERT_EQ(world_.starts.size(), world_.doors.size());
  ASSERT_EQ(world_.goals.size(), world_.doors.size());
  for (std::size_t i = 0; i < world_.doors.size(); ++i) {
    const Door& d = world_.doors[i];
    EXPECT_GT((world_.starts[i].pose.translation() - d.center()).dot(d.normal()), 1.0);
    EXPECT_LT((world_.goals[i].pose.translation() - d.center()).dot(d.normal()), -1.0);
  }
}

TEST(DoorSetScriptTest, DoorsJsonIsWhatTheScriptWrites) {
  if (std::system("python3 -c pass > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 not found";
  const std::string dir = std::string(AUTOCHAIR_SOURCE_DIR) + "/hw/sim/worlds/";
  const std::string out =
      (std::filesystem::temp_directory_path() / ("doors_" + std::to_string(::getpid()) + ".json"))
          .string();
  ASSERT_EQ(std::system(("python3 " + dir + "make_door_set.py " + out).c_str()), 0);
  const auto read = [](const std::string& path) {
    std::ostringstream s;
    s << std::ifstream(path).rdbuf();
    return s.str();
  };
  const std::string written = read(out);
  std::filesystem::remove(out);
  EXPECT_EQ(written, read(dir + "doors.json")) << "run hw/sim/worlds/make_door_set.py";
}

// ---- The office and the apartment. ----

std::vector<std::string> Names(const std::vector<NamedPose>& poses) {
  std::vector<std::string> out;
  for (const NamedPose& p : poses) out.push_back(p.name);
  return out;
}

TEST(OfficeTest, HasRoomsCorridorsAPersonAndNamedGoals) {
  const World w = Bundled("office");
  EXPECT_THAT(Names(w.goals), ::testing::IsSupersetOf({"kitchen", "reception", "office 1",
                                                       "office 2", "meeting room"}));
  EXPECT_GE(w.starts.size(), 2u);
  ASSERT_FALSE(w.people.empty());
  const Person& walker = w.people[0];
  EXPECT_TRUE(walker.loop);
  EXPECT_GT(walker.speed, 0.0);
  std::set<double> angles;
  for (const Door& d : w.doors) {
    EXPECT_GE(d.width(), 0.85) << d.name;
    if (d.leaf) angles.insert(d.leaf->open_deg);
  }
  EXPECT_GE(w.doors.size(), 6u);
  EXPECT_GE(angles.size(), 3u);  // leaves open at several angles
}

TEST(OfficeTest, CorridorsAreAtLeastOneAndAHalfMetresWide) {
  const Scene scene = BuildScene(Bundled("office"));
  const Eigen::Vector2d north(0, 1), east(1, 0);
  for (double x = 4.5; x <= 19.0; x += 0.25) {  // the main corridor, y = 5..7
    const Eigen::Vector2d p(x, 6.0);
    EXPECT_GE(FreeRun(scene, p, north, 3.0) + FreeRun(scene, p, -north, 3.0), 1.5) << "x = " << x;
  }
  for (double y = 2.7; y <= 4.9; y += 0.2) {  // the side corridor to the copy room, x = 13..15
    const Eigen::Vector2d p(14.0, y);
    EXPECT_GE(FreeRun(scene, p, east, 3.0) + FreeRun(scene, p, -east, 3.0), 1.5) << "y = " << y;
  }
}

TEST(ApartmentTest, HasNarrowDoorsATableASofaAndAStepDown) {
  const World w = Bundled("apartment");
  for (const Door& d : w.doors) {
    EXPECT_GE(d.width(), 0.81 - 1e-9) << d.name;
    EXPECT_LE(d.width(), 0.86 + 1e-9) << d.name;
  }
  ASSERT_EQ(w.floor.holes.size(), 1u);
  EXPECT_NEAR(w.floor.holes[0].depth, 0.15, 0.03);
  bool table = false, sofa = false;
  for (const Box& b : w.boxes) {
    if (b.name == "kitchen table top") {
      table = true;
      EXPECT_DOUBLE_EQ(b.z_bottom, 0.70);
      EXPECT_DOUBLE_EQ(b.z_top, 0.74);
    }
    sofa = sofa || b.name == "sofa";
  }
  EXPECT_TRUE(table);
  EXPECT_TRUE(sofa);
  EXPECT_THAT(Names(w.goals),
              ::testing::IsSupersetOf({"kitchen", "bedroom", "bathroom", "living room"}));
  EXPECT_FALSE(w.door_trials.empty());
}

TEST(ApartmentTest, TheStepDownIsSeenByTheFootprintCheck) {
  // A goal in the sunken living room would be refused: the check the other tests rely on works.
  const World w = Bundled("apartment");
  const Eigen::Vector2d inside = 0.5 * (w.floor.holes[0].polygon[0] + w.floor.holes[0].polygon[2]);
  EXPECT_THAT(Contacts(BuildScene(w), Footprint(nav::Pose2(inside.x(), inside.y(), 0.0), 0.0)),
              ::testing::Contains("floor hole"));
}

// ---- Finding worlds by name or path. ----

TEST(LoadWorldTest, ABundledNameComesFirst) {
  auto w = LoadWorld("office");
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "office");
}

TEST(LoadWorldTest, OtherwiseAPath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("lw_" + std::to_string(::getpid()) + ".json"))
          .string();
  std::ofstream(path) << R"({"format": "autochair-world/1", "name": "mine"})";
  auto w = LoadWorld(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "mine");
}

TEST(LoadWorldTest, NeitherIsNotFound) {
  auto w = LoadWorld("offices");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), "world_not_found");
  EXPECT_EQ(w.status().message(),
            "\"offices\" is neither a bundled world (apartment, doors, office) nor a world file");
}

TEST(LoadBundledWorldTest, AnUnknownNameListsTheBundledOnes) {
  auto w = LoadBundledWorld("office.json");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), "world_not_found");
  EXPECT_THAT(w.status().message(), HasSubstr("(bundled worlds: apartment, doors, office)"));
}

}  // namespace
}  // namespace autochair::hw::sim
