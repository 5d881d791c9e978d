#include "nav/doors/door_path.h"

#include <gtest/gtest.h>

#include <cmath>

namespace autochair::nav::doors {
namespace {

const Eigen::Vector2d kCentre(0.0, 0.0);
const Eigen::Vector2d kAxis(0.0, 1.0);  // through the door toward +y

// Poses on the straight run (within approach before and exit beyond) are on the axis, heading
// along it.
void ExpectStraightRun(const std::vector<Pose2>& path, double from_along) {
  int on_run = 0;
  for (const Pose2& p : path) {
    if (p.y() < from_along + 0.01) continue;
    ++on_run;
    EXPECT_NEAR(p.x(), 0.0, 1e-6) << p;
    EXPECT_NEAR(std::remainder(p.yaw() - M_PI / 2, 2 * M_PI), 0.0, 1e-6) << p;
  }
  EXPECT_GT(on_run, 10);
}

TEST(DoorPathTest, OffTheLineItGoesToTheRunStartThenStraightThrough) {
  const DoorPathOptions o;
  const auto path = DoorPath(Pose2(0.7, -2.5, 1.2), kCentre, kAxis, o);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), Pose2(0.7, -2.5, 1.2));
  EXPECT_NEAR(path.back().y(), o.exit_m, 1e-9);
  ExpectStraightRun(path, -o.approach_m);
}

TEST(DoorPathTest, OnTheLineItDrivesStraightOn) {
  const auto path = DoorPath(Pose2(0.05, -1.5, M_PI / 2 + 0.1), kCentre, kAxis);
  // No detour to the run's start: every pose is further along than the one before.
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_GT(path[i].y(), path[i - 1].y() - 1e-9);
}

TEST(DoorPathTest, NearTheDoorAndBesideItStepsOntoTheLineFirst) {
  const DoorPathOptions o;
  const auto path = DoorPath(Pose2(0.6, -0.8, M_PI / 2), kCentre, kAxis, o);
  // The run starts no nearer than min_approach_m.
  ExpectStraightRun(path, -o.min_approach_m);
  bool reached_line = false;
  for (const Pose2& p : path) reached_line |= std::abs(p.x()) < 1e-6 && p.y() <= -0.6 + 1e-6;
  EXPECT_TRUE(reached_line);
}

// A leaf standing out on the approach side beside the usual run start: the run starts where the
// chair can turn onto it, and only as much farther back as that needs.
TEST(DoorPathTest, TheRunStartsWhereTheChairCanTurnOntoIt) {
  const DoorPathOptions o;
  const Eigen::Vector2d leaf_end(-0.45, -0.9);  // a 0.9 m leaf hinged at the left edge
  const double turn_radius = 0.68;              // the chair's corners, plus a margin
  const auto can_turn = [&](const Eigen::Vector2d& at) {
    return (at - leaf_end).norm() > turn_radius;
  };
  const auto path = DoorPath(Pose2(0.4, -2.5, M_PI / 2), kCentre, kAxis, o, std::nullopt, can_turn);
  // The first pose on the axis is the run start: free to turn, and the nearest such on the grid
  // of kRunStep steps from approach_m.
  const Pose2* run_start = nullptr;
  for (const Pose2& p : path) {
    if (std::abs(p.x()) < 1e-6) {
      run_start = &p;
      break;
    }
  }
  ASSERT_NE(run_start, nullptr);
  EXPECT_TRUE(can_turn(run_start->translation()));
  EXPECT_LT(run_start->y(), -o.approach_m);
  EXPECT_FALSE(can_turn(run_start->translation() + Eigen::Vector2d(0, kRunStep)));
  ExpectStraightRun(path, run_start->y());
  // Without the leaf it is the usual one.
  const auto free = DoorPath(Pose2(0.4, -2.5, M_PI / 2), kCentre, kAxis, o, std::nullopt,
                             [](const Eigen::Vector2d&) { return true; });
  EXPECT_EQ(free, DoorPath(Pose2(0.4, -2.5, M_PI / 2), kCentre, kAxis, o));
  // Nowhere to turn within max_approach_m: the usual one too (the controller then says why).
  const auto nowhere = DoorPath(Pose2(0.4, -2.5, M_PI / 2), kCentre, kAxis, o, std::nullopt,
                                [](const Eigen::Vector2d&) { return false; });
  EXPECT_EQ(nowhere, free);
}

// Replanned once the chair is in the frame or past it, off the line: straight on to the exit
// from where it is, never back to the run's start (that would turn it round in the doorway).
TEST(DoorPathTest, InTheFrameOrPastItItGoesStraightOnToTheExit) {
  const DoorPathOptions o;
  for (const Pose2& start : {Pose2(0.15, 0.3, M_PI / 2 - 0.1), Pose2(-0.2, -0.2, M_PI / 2 + 0.4),
                             Pose2(0.3, 0.0, M_PI / 2)}) {
    const auto path = DoorPath(start, kCentre, kAxis, o);
    ASSERT_FALSE(path.empty());
    for (std::size_t i = 1; i < path.size(); ++i) {
      EXPECT_GT(path[i].y(), path[i - 1].y() - 1e-9) << start;
    }
    EXPECT_NEAR(path.back().x(), 0.0, 1e-9);
    EXPECT_NEAR(path.back().y(), o.exit_m, 1e-9);
  }
}

// Along a leaf leaning over the opening the axis is tilted from the opening's normal: the runs
// are lengthened so that they still start approach_m before the opening's line and end exit_m
// beyond it.
TEST(DoorPathTest, TiltedAxisRunsStillReachApproachAndExitDistances) {
  const DoorPathOptions o;
  const Eigen::Vector2d tilted(std::sqrt(0.5), std::sqrt(0.5));
  const auto path = DoorPath(Pose2(-0.5, -3.0, M_PI / 2), kCentre, tilted, o, kAxis);
  ASSERT_FALSE(path.empty());
  EXPECT_NEAR(path.back().y(), o.exit_m, 1e-9);
  EXPECT_NEAR(path.back().x(), o.exit_m, 1e-9);
  EXPECT_NEAR(path.back().yaw(), M_PI / 4, 1e-9);
  bool run_start = false;
  for (const Pose2& p : path) {
    run_start |= std::abs(p.y() + o.approach_m) < 1e-6 && std::abs(p.x() + o.approach_m) < 1e-6;
  }
  EXPECT_TRUE(run_start);
}

TEST(DoorPathTest, PosesAreDenseAndEndSquareToTheDoor) {
  const DoorPathOptions o;
  const auto path = DoorPath(Pose2(-1.0, -3.0, 0.0), kCentre, kAxis, o);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_LE((path[i].translation() - path[i - 1].translation()).norm(), o.spacing_m + 1e-9);
  }
  EXPECT_NEAR(path.back().yaw(), M_PI / 2, 1e-9);
}

}  // namespace
}  // namespace autochair::nav::doors
