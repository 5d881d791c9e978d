// The local controller keeps out of where a walking person will be (the tracker's prediction),
// closed loop against a simulated chair with the drive's latency.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "nav/core/moving_obstacle.h"
#include "nav/planning/local_controller.h"
#include "tests/nav/planning/local_sim.h"

namespace autochair::nav::planning {
namespace {

using testing::ChairSim;
using testing::PolylinePath;

const costmap::Footprint kChair = costmap::Footprint::FromChair(ChairModel{});

// A person walking a straight line at constant velocity from t = 0.
struct Walker {
  Eigen::Vector2d start;
  Eigen::Vector2d velocity;
  double radius = 0.25;
  Eigen::Vector2d At(double t) const { return start + t * velocity; }
};

// Gap between the chair's (unpadded) rectangle and the walker's disc, m.
double Gap(const Pose2& pose, const Eigen::Vector2d& centre, double radius) {
  const Eigen::Vector2d q = pose.inverse() * centre;
  const double dx = std::max({kChair.back - q.x(), 0.0, q.x() - kChair.front});
  const double dy = std::max(std::abs(q.y()) - kChair.half_width, 0.0);
  return std::hypot(dx, dy) - radius;
}

// Drives the path (10 m straight ahead by default) for 15 s with the walker about; the smallest
// gap seen. `statuses` counts the controller's statuses.
double SmallestGap(const Walker& walker, bool tell_controller, double* progress = nullptr,
                   std::vector<Eigen::Vector2d> path = {{0, 0}, {10, 0}},
                   std::map<ControlStatus, int>* statuses = nullptr) {
  LocalController controller(LocalControllerOptions{}, kChair);
  controller.SetPath(PolylinePath(path, 0.0));
  const costmap::Costmap map({-4.0, -6.0}, 0.05, 320, 240, costmap::kFreeCost);
  ChairSim chair;
  chair.pose = Pose2(0, 0, 0);
  double smallest = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 150; ++step) {
    ControlInput in;
    in.now = TimeFromSeconds(chair.time);
    in.map_T_base = chair.pose;
    in.velocity = chair.velocity;
    in.local_costmap = &map;
    if (tell_controller) {
      in.moving.push_back({walker.At(chair.time), walker.velocity, walker.radius, in.now});
    }
    const ControlOutput out = controller.Step(in);
    if (statuses) ++(*statuses)[out.status];
    chair.Command(out.command);
    chair.Advance(0.1, [&](const Pose2& pose) {
      smallest = std::min(smallest, Gap(pose, walker.At(chair.time), walker.radius));
    });
  }
  if (progress) *progress = chair.pose.x();
  return smallest;
}

TEST(MovingObstacleTest, LetsAPersonCrossingThePathGoFirst) {
  // Crossing at x = 3.5 about when the chair gets there.
  const Walker walker{{3.5, -4.5}, {0.0, 1.0}};
  EXPECT_LE(SmallestGap(walker, false), 0.0);
  EXPECT_GT(SmallestGap(walker, true), 0.05);
}

TEST(MovingObstacleTest, APersonWalkingAwayAheadIsFollowedNotFeared) {
  const Walker walker{{3.0, 0.0}, {0.8, 0.0}};
  double progress = 0;
  EXPECT_GT(SmallestGap(walker, true, &progress), 0.05);
  EXPECT_GT(progress, 4.0);  // it keeps driving behind them
}

TEST(MovingObstacleTest, MakesWayForSomeoneWalkingAtTheWaitingChair) {
  // The chair waits to turn left across the lane of someone walking towards it (people do not
  // avoid the chair); their lane covers its left side.
  const Walker walker{{5.0, 0.45}, {-1.0, 0.0}};
  const std::vector<Eigen::Vector2d> turn_left = {{0, 0}, {0.4, 0}, {0.4, 3.0}};
  EXPECT_LE(SmallestGap(walker, false, nullptr, turn_left), 0.0);  // blind, it is walked into
  std::map<ControlStatus, int> statuses;
  EXPECT_GT(SmallestGap(walker, true, nullptr, turn_left, &statuses), 0.0);
  EXPECT_GT(statuses[ControlStatus::kYielding], 0);
}

}  // namespace
}  // namespace autochair::nav::planning
