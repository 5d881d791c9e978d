#include "hw/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace autochair::hw::sim {
namespace {

// Asserts that `person` stands at (x, y) at time t (s), to a micrometre.
void ExpectAt(const Person& person, double t, double x, double y) {
  const Eigen::Vector2d p = PersonPosition(person, t);
  EXPECT_NEAR(p.x(), x, 1e-6) << "at t = " << t;
  EXPECT_NEAR(p.y(), y, 1e-6) << "at t = " << t;
}

Person Walker(std::vector<Eigen::Vector2d> path, double speed, bool loop) {
  Person p;
  p.path = std::move(path);
  p.speed = speed;
  p.loop = loop;
  return p;
}

TEST(PersonPositionTest, BackAndForthReversesAtTheEnds) {
  // 4 m out and 4 m back at 1 m/s: an 8 s cycle.
  const Person p = Walker({{0, 0}, {4, 0}}, 1.0, false);
  ExpectAt(p, 0.0, 0, 0);
  ExpectAt(p, 2.0, 2, 0);
  ExpectAt(p, 3.5, 3.5, 0);
  ExpectAt(p, 6.0, 2, 0);  // on the way back
  ExpectAt(p, 7.5, 0.5, 0);
  ExpectAt(p, 9.0, 1, 0);  // the second cycle
  ExpectAt(p, 8 * 100 + 5.0, 3, 0);
}

TEST(PersonPositionTest, BackAndForthRetracesEveryVertex) {
  // An L: (0,0) -> (3,0) -> (3,2), then back the same way; 10 m per cycle at 2 m/s.
  const Person p = Walker({{0, 0}, {3, 0}, {3, 2}}, 2.0, false);
  ExpectAt(p, 1.0, 2, 0);
  ExpectAt(p, 2.0, 3, 1);
  ExpectAt(p, 3.0, 3, 1);  // coming back down the short leg
  ExpectAt(p, 4.0, 2, 0);
  ExpectAt(p, 5.25, 0.5, 0);  // 10.5 m: the next cycle
}

TEST(PersonPositionTest, LoopClosesThePath) {
  // A 2 m square at 2 m/s: 8 m, a 4 s cycle, the last leg back from (0,2) to (0,0).
  const Person p = Walker({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, 2.0, true);
  ExpectAt(p, 0.5, 1, 0);
  ExpectAt(p, 1.5, 2, 1);
  ExpectAt(p, 2.5, 1, 2);
  ExpectAt(p, 3.5, 0, 1);  // on the closing leg, not turning back at (0,2)
  ExpectAt(p, 4.5, 1, 0);
}

TEST(PersonPositionTest, WaitsAtEveryVertex) {
  Person p = Walker({{0, 0}, {4, 0}}, 1.0, false);
  p.wait_s = 1.0;  // cycle: 4 s out, 1 s wait, 4 s back, 1 s wait
  ExpectAt(p, 3.0, 3, 0);
  ExpectAt(p, 4.5, 4, 0);  // waiting at the far end
  ExpectAt(p, 5.5, 3.5, 0);
  ExpectAt(p, 9.5, 0, 0);  // waiting back at the start
  ExpectAt(p, 10.5, 0.5, 0);
}

TEST(PersonPositionTest, LoopWaitsAtEveryVertexToo) {
  Person p = Walker({{0, 0}, {2, 0}, {2, 2}}, 1.0, true);
  p.wait_s = 0.5;  // legs of 2, 2 and 2.83 m, each followed by a 0.5 s pause
  ExpectAt(p, 2.25, 2, 0);
  ExpectAt(p, 3.5, 2, 1);
  ExpectAt(p, 4.75, 2, 2);
  ExpectAt(p, 5.0 + std::sqrt(2.0), 1, 1);  // half way down the diagonal back to the start
}

TEST(PersonPositionTest, StandsAtTheFirstVertexUntilStartS) {
  Person p = Walker({{1, 1}, {5, 1}}, 1.0, false);
  p.start_s = 3.0;
  ExpectAt(p, 0.0, 1, 1);
  ExpectAt(p, 2.9, 1, 1);
  ExpectAt(p, 3.5, 1.5, 1);
  ExpectAt(p, 5.0, 3, 1);
}

TEST(PersonPositionTest, DegeneratePathsStandStill) {
  ExpectAt(Walker({{2, 3}}, 1.0, true), 10.0, 2, 3);
  ExpectAt(Walker({{2, 3}, {4, 3}}, 0.0, false), 10.0, 2, 3);  // speed 0
  ExpectAt(Walker({}, 1.0, false), 10.0, 0, 0);
}

TEST(WorldTest, FindDoorByName) {
  World w;
  w.doors.resize(2);
  w.doors[0].name = "A";
  w.doors[1].name = "B";
  EXPECT_EQ(w.FindDoor("B"), &w.doors[1]);
  EXPECT_EQ(w.FindDoor("C"), nullptr);
}

TEST(DoorTest, NormalPointsToSidePlus) {
  Door d;
  d.left = {1, 0};
  d.right = {1, 2};  // along +y, so the normal is -x
  EXPECT_NEAR(d.width(), 2.0, 1e-12);
  EXPECT_TRUE(d.center().isApprox(Eigen::Vector2d(1, 1)));
  EXPECT_TRUE(d.normal().isApprox(Eigen::Vector2d(-1, 0)));
}

}  // namespace
}  // namespace autochair::hw::sim
