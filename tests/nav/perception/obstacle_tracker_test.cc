#include "nav/perception/obstacle_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace autochair::nav::perception {
namespace {

// The front half of a 0.25 m disc at `c` as seen from the origin side: what the camera gets of
// a person.
std::vector<Eigen::Vector2d> PersonPoints(const Eigen::Vector2d& c) {
  std::vector<Eigen::Vector2d> out;
  const double facing = std::atan2(-c.y(), -c.x());
  for (int k = -6; k <= 6; ++k) {
    const double a = facing + k * 0.12;
    out.push_back(c + 0.25 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

// A scan from the origin that sees everything within 6 m (clear), or nothing (unknown).
LaserScan Scan(bool sees) {
  LaserScan scan;
  scan.angle_min = -static_cast<float>(M_PI);
  scan.angle_increment = static_cast<float>(2 * M_PI / 360);
  scan.range_min = 0.1f;
  scan.range_max = 6.0f;
  scan.ranges.assign(360, sees ? LaserScan::kClear : LaserScan::kUnknown);
  return scan;
}

Time At(double s) { return TimeFromSeconds(100.0 + s); }

TEST(ObstacleTrackerTest, EstimatesTheVelocityOfAWalkingPerson) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 20; ++k) {  // 2 s at 10 Hz, walking +y at 1 m/s, 3 m ahead
    const double t = 0.1 * k;
    tracker.Update(At(t), PersonPoints({3.0, -1.0 + t}), Pose2(), Scan(true));
  }
  const auto moving = tracker.Moving();
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_NEAR(moving[0].velocity.x(), 0.0, 0.1);
  EXPECT_NEAR(moving[0].velocity.y(), 1.0, 0.1);
  // The visible half's centroid is a little nearer than the centre.
  EXPECT_NEAR(moving[0].position.y(), 1.0, 0.15);
  EXPECT_GE(moving[0].radius, TrackerOptions{}.min_radius_m);
}

TEST(ObstacleTrackerTest, SomethingStandingStillIsNotMoving) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 20; ++k) {
    tracker.Update(At(0.1 * k), PersonPoints({2.0, 0.5}), Pose2(), Scan(true));
  }
  EXPECT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.Moving().empty());
}

TEST(ObstacleTrackerTest, WallsAreStructureNotTracks) {
  std::vector<Eigen::Vector2d> wall;
  for (double x = -2; x <= 2; x += 0.05) wall.emplace_back(x, 3.0);
  ObstacleTracker tracker;
  tracker.Update(At(0), wall, Pose2(), Scan(true));
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(ObstacleTrackerTest, APersonOutOfViewIsPredictedOnThenForgotten) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 20; ++k) {
    tracker.Update(At(0.1 * k), PersonPoints({3.0, -1.0 + 0.1 * k}), Pose2(), Scan(true));
  }
  // Out of view (the scan knows nothing there): predicted along for coast_s.
  tracker.Update(At(3.0), {}, Pose2(), Scan(false));
  auto moving = tracker.Moving();
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_NEAR(moving[0].position.y(), 2.0, 0.2);
  tracker.Update(At(2.0 + TrackerOptions{}.coast_s + 0.5), {}, Pose2(), Scan(false));
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(ObstacleTrackerTest, APersonThatShouldBeSeenButIsNotIsDropped) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 10; ++k)
    tracker.Update(At(0.1 * k), PersonPoints({2.0, 0.0}), Pose2(), Scan(true));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  tracker.Update(At(1.1), {}, Pose2(), Scan(true));
  tracker.Update(At(1.2), {}, Pose2(), Scan(true));
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(ObstacleTrackerTest, TwoPeopleKeepTheirOwnTracks) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    auto points = PersonPoints({3.0, -1.0 + t});
    const auto other = PersonPoints({-1.0 + 0.8 * t, 3.0});
    points.insert(points.end(), other.begin(), other.end());
    tracker.Update(At(t), points, Pose2(), Scan(true));
  }
  const auto moving = tracker.Moving();
  ASSERT_EQ(moving.size(), 2u);
  for (const auto& m : moving) EXPECT_NEAR(m.velocity.norm(), m.position.x() > 2 ? 1.0 : 0.8, 0.12);
}

TEST(ObstacleTrackerTest, AWalkingPersonLeavesAVacatedTrail) {
  ObstacleTracker tracker;
  std::vector<VacatedDisc> vacated;
  for (int k = 0; k <= 20; ++k) {  // 2 s at 10 Hz, walking +y at 1 m/s, 3 m ahead
    const double t = 0.1 * k;
    tracker.Update(At(t), PersonPoints({3.0, -1.0 + t}), Pose2(), Scan(true));
    for (const VacatedDisc& d : tracker.TakeVacated()) vacated.push_back(d);
  }
  ASSERT_FALSE(vacated.empty());
  // The first sighting, where the person stood before anyone knew they walk, is freed too.
  EXPECT_NEAR(vacated.front().centre.y(), -1.0, 0.15);
  const double now_y = tracker.tracks().front().position.y();
  for (const VacatedDisc& d : vacated) {
    EXPECT_NEAR(d.centre.x(), 3.0, 0.3);  // the seen half's centroid, nearer than the centre
    EXPECT_GE(d.radius, TrackerOptions{}.min_radius_m);
    // Never where the person still is.
    EXPECT_GT(now_y - d.centre.y(), 2 * TrackerOptions{}.min_radius_m) << d.centre.y();
  }
  // Each point once.
  for (std::size_t i = 1; i < vacated.size(); ++i) {
    EXPECT_GT(vacated[i].centre.y() - vacated[i - 1].centre.y(), 0.05);
  }
  EXPECT_TRUE(tracker.TakeVacated().empty());
}

// A camera whose view ends at bearing `edge` (rad, from the origin): the scan knows nothing
// beyond it, and `points` beyond it are not seen.
LaserScan ScanUpTo(double edge) {
  LaserScan scan = Scan(true);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (scan.angle_min + static_cast<double>(i) * scan.angle_increment > edge) {
      scan.ranges[i] = LaserScan::kUnknown;
    }
  }
  return scan;
}
std::vector<Eigen::Vector2d> SeenUpTo(const std::vector<Eigen::Vector2d>& points, double edge) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : points) {
    if (std::atan2(p.y(), p.x()) <= edge) out.push_back(p);
  }
  return out;
}
// Whether some vacated disc covers p.
bool Covered(const std::vector<VacatedDisc>& vacated, const Eigen::Vector2d& p) {
  for (const VacatedDisc& d : vacated) {
    if ((d.centre - p).norm() <= d.radius) return true;
  }
  return false;
}

TEST(ObstacleTrackerTest, WhatWasSeenOfAPersonWalkingOutOfViewIsVacatedToo) {
  // Walking +y at 1 m/s, 3 m ahead, out through the view's edge at bearing 0: for a while only
  // part of them is seen (the memory took that part in), then nothing.
  ObstacleTracker tracker;
  std::vector<VacatedDisc> vacated;
  std::vector<Eigen::Vector2d> glimpses;  // what was seen of them while partly in view
  for (int k = 0; k <= 45; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d centre(3.0, -1.5 + t);
    const auto seen = SeenUpTo(PersonPoints(centre), 0.0);
    if (centre.y() > -0.25 && !seen.empty())
      glimpses.insert(glimpses.end(), seen.begin(), seen.end());
    tracker.Update(At(t), seen, Pose2(), ScanUpTo(0.0));
    for (const VacatedDisc& d : tracker.TakeVacated()) vacated.push_back(d);
  }
  ASSERT_FALSE(glimpses.empty());
  for (const Eigen::Vector2d& p : glimpses) EXPECT_TRUE(Covered(vacated, p)) << p.transpose();
}

TEST(ObstacleTrackerTest, AFirstGlimpseAtTheEdgeOfTheViewIsTheirsOnceTheyAreTracked) {
  // Walking -y into the view through its edge at bearing 0, then on across it.
  ObstacleTracker tracker;
  std::vector<VacatedDisc> vacated;
  std::vector<Eigen::Vector2d> glimpses;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d centre(3.0, 0.3 - t);
    const auto seen = SeenUpTo(PersonPoints(centre), 0.0);
    if (centre.y() > 0.0 && !seen.empty())
      glimpses.insert(glimpses.end(), seen.begin(), seen.end());
    tracker.Update(At(t), seen, Pose2(), ScanUpTo(0.0));
    for (const VacatedDisc& d : tracker.TakeVacated()) vacated.push_back(d);
  }
  ASSERT_FALSE(glimpses.empty());
  for (const Eigen::Vector2d& p : glimpses) EXPECT_TRUE(Covered(vacated, p)) << p.transpose();
}

TEST(ObstacleTrackerTest, AWallStubCutByTheViewIsNoTrailOfSomeoneWalkingPast) {
  // The stub of a wall at the view's edge, 0.7 m beside the line a person walks along.
  ObstacleTracker tracker;
  std::vector<VacatedDisc> vacated;
  const Eigen::Vector2d stub(3.0, 0.05);
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    std::vector<Eigen::Vector2d> points =
        SeenUpTo({stub, stub + Eigen::Vector2d(0.05, 0.0), stub + Eigen::Vector2d(0.0, -0.05),
                  stub + Eigen::Vector2d(0.05, 0.05)},
                 0.0);
    const auto person = SeenUpTo(PersonPoints({2.3, 0.3 - t}), 0.0);
    points.insert(points.end(), person.begin(), person.end());
    tracker.Update(At(t), points, Pose2(), ScanUpTo(0.0));
    for (const VacatedDisc& d : tracker.TakeVacated()) vacated.push_back(d);
  }
  ASSERT_FALSE(vacated.empty());         // the person's trail is freed...
  EXPECT_FALSE(Covered(vacated, stub));  // ... but not the wall beside it
}

TEST(ObstacleTrackerTest, SomethingStandingStillLeavesNoTrail) {
  ObstacleTracker tracker;
  for (int k = 0; k <= 40; ++k) {
    // A coat rack, its cluster's centre jittering by a few centimetres.
    const double jitter = 0.04 * ((k % 3) - 1);
    tracker.Update(At(0.1 * k), PersonPoints({2.0, 0.5 + jitter}), Pose2(), Scan(true));
    EXPECT_TRUE(tracker.TakeVacated().empty()) << k;
  }
}

TEST(ObstacleTrackerTest, BadPointsAreIgnored) {
  ObstacleTracker tracker;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tracker.Update(At(0), {{nan, 1.0}, {1.0, nan}}, Pose2(), Scan(true));
  EXPECT_TRUE(tracker.tracks().empty());
}

}  // namespace
}  // namespace autochair::nav::perception
