#include "nav/planning/local_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/nav/planning/local_sim.h"

namespace autochair::nav::planning {
namespace {

using costmap::Costmap;
using costmap::Footprint;
using costmap::kFreeCost;
using testing::Box;
using testing::ChairSim;
using testing::ClosedLoopResult;
using testing::PolylinePath;
using testing::RunClosedLoop;

constexpr double kPi = std::numbers::pi;
const Footprint kChair = Footprint::FromChair(ChairModel{});

// A 16 m x 12 m free map at 5 cm, lower-left corner at (-4, -6).
Costmap FreeMap() { return Costmap({-4.0, -6.0}, 0.05, 320, 240, kFreeCost); }

struct Scenario {
  std::vector<Pose2> path;
  Pose2 start;
  Costmap map = FreeMap();
};

ClosedLoopResult Drive(Scenario& s, LocalControllerOptions options = {}, int max_steps = 600) {
  LocalController controller(options, kChair);
  controller.SetPath(s.path);
  ChairSim chair;
  chair.pose = s.start;
  return RunClosedLoop(controller, chair, s.map, kChair, max_steps);
}

void ExpectArrivedCleanly(const ClosedLoopResult& r, double max_cross_track) {
  const LocalControllerOptions o;
  EXPECT_TRUE(r.arrived) << "status " << ControlStatusCode(r.last_status);
  EXPECT_FALSE(r.contact);
  EXPECT_FALSE(r.moved_after_arrival);
  EXPECT_FALSE(r.accel_violation);
  EXPECT_LE(r.final_distance, o.xy_goal_tolerance);
  EXPECT_LE(r.final_yaw_error, o.yaw_goal_tolerance);
  EXPECT_LE(r.max_cross_track, max_cross_track);
}

TEST(LocalControllerLoopTest, FollowsAStraightPath) {
  Scenario s{PolylinePath({{0, 0}, {6, 0}}, 0.0), Pose2(0, 0, 0)};
  const ClosedLoopResult r = Drive(s);
  ExpectArrivedCleanly(r, 0.05);
  // 6 m at up to 1 m/s with gentle acceleration: well under 15 s.
  EXPECT_LT(r.steps, 150);
}

TEST(LocalControllerLoopTest, FollowsAnLShapedPath) {
  Scenario s{PolylinePath({{0, 0}, {4, 0}, {4, 4}}, kPi / 2), Pose2(0, 0, 0)};
  ExpectArrivedCleanly(Drive(s), 0.35);
}

TEST(LocalControllerLoopTest, FollowsAnSPath) {
  std::vector<Eigen::Vector2d> corners;
  for (int i = 0; i <= 80; ++i) {
    const double x = 0.1 * i;
    corners.emplace_back(x, 1.0 * std::sin(2 * kPi * x / 8.0));
  }
  const double goal_yaw = std::atan2(2 * kPi / 8.0, 1.0);  // the curve's slope at x = 8
  Scenario s{PolylinePath(corners, goal_yaw), Pose2(0, 0, std::atan(2 * kPi / 8.0))};
  ExpectArrivedCleanly(Drive(s), 0.25);
}

TEST(LocalControllerLoopTest, TurnsOnTheSpotToAPathBehind) {
  Scenario s{PolylinePath({{0, 0}, {-4, 0}}, kPi), Pose2(0, 0, 0)};
  ExpectArrivedCleanly(Drive(s), 0.3);
}

TEST(LocalControllerLoopTest, TurnsToTheGoalYawAfterArriving) {
  Scenario s{PolylinePath({{0, 0}, {3, 0}}, -kPi / 2), Pose2(0, 0, 0)};
  ExpectArrivedCleanly(Drive(s), 0.05);
}

TEST(LocalControllerLoopTest, StartsFromAPoseOffThePath) {
  Scenario s{PolylinePath({{0, 0}, {6, 0}}, 0.0), Pose2(0.3, 0.4, 0.3)};
  ExpectArrivedCleanly(Drive(s), 0.6);
}

TEST(LocalControllerLoopTest, PassesA90cmDoorway) {
  Scenario s{PolylinePath({{0, 0}, {6, 0}}, 0.0), Pose2(0, 0, 0)};
  Box(s.map, {3.0, 0.45}, {3.1, 3.0});  // a wall across with a 0.9 m door on the path
  Box(s.map, {3.0, -3.0}, {3.1, -0.45});
  ExpectArrivedCleanly(Drive(s), 0.05);
}

TEST(LocalControllerLoopTest, HoldsTheLineThroughAnADAMinimumDoorFromAnOffsetStart) {
  // 0.80 m clear leaves 7 cm each side of the 0.66 m chair: less than the sampler's 5 cm margin
  // plus half a cell, so only the tracked run (2 cm margin) gets through, and only on the line.
  for (const Pose2& start : {Pose2(0, 0.04, 0.03), Pose2(0, -0.05, 0.0), Pose2(0, 0.0, -0.05)}) {
    Scenario s{PolylinePath({{0, 0}, {6, 0}}, 0.0), start};
    Box(s.map, {3.0, 0.40}, {3.1, 3.0});
    Box(s.map, {3.0, -3.0}, {3.1, -0.40});
    const ClosedLoopResult r = Drive(s);
    EXPECT_TRUE(r.arrived) << "status " << ControlStatusCode(r.last_status) << " from y "
                           << start.y() << " yaw " << start.yaw();
    EXPECT_FALSE(r.contact);
    EXPECT_LE(r.max_cross_track, 0.055);
  }
}

TEST(LocalControllerLoopTest, StopsBeforeAnObstacleOnThePathAndFollowsADetourRoundIt) {
  Scenario s{PolylinePath({{0, 0}, {8, 0}}, 0.0), Pose2(0, 0, 0)};
  Box(s.map, {3.8, -0.2}, {4.2, 0.2});  // a 40 cm box on the path, open space around it
  LocalController controller(LocalControllerOptions{}, kChair);
  controller.SetPath(s.path);
  ChairSim chair;
  ClosedLoopResult r = RunClosedLoop(controller, chair, s.map, kChair, 200, 0);
  EXPECT_FALSE(r.contact);
  EXPECT_FALSE(r.accel_violation);
  EXPECT_EQ(r.last_status, ControlStatus::kBlocked);
  EXPECT_LT(chair.pose.x() + kChair.front, 3.8);
  EXPECT_GT(chair.pose.x() + kChair.front, 3.8 - 1.0);  // drove up to it
  // The global planner's next path goes round it; the chair follows without touching it.
  controller.SetPath(PolylinePath({chair.pose.translation(), {3.0, 0.8}, {5.0, 0.8}, {8, 0}}, 0));
  r = RunClosedLoop(controller, chair, s.map, kChair, 400);
  EXPECT_TRUE(r.arrived) << ControlStatusCode(r.last_status);
  EXPECT_FALSE(r.contact);
  EXPECT_FALSE(r.accel_violation);
  EXPECT_FALSE(r.moved_after_arrival);
}

TEST(LocalControllerLoopTest, ABlockedCorridorStopsWithBlockedStatus) {
  Scenario s{PolylinePath({{0, 0}, {8, 0}}, 0.0), Pose2(0, 0, 0)};
  Box(s.map, {-2, 0.6}, {10, 0.7});  // corridor walls, 1.2 m apart
  Box(s.map, {-2, -0.7}, {10, -0.6});
  Box(s.map, {4.0, -0.7}, {4.1, 0.7});  // and a wall across it
  LocalController controller(LocalControllerOptions{}, kChair);
  controller.SetPath(s.path);
  ChairSim chair;
  const ClosedLoopResult r = RunClosedLoop(controller, chair, s.map, kChair, 300, 0);
  EXPECT_FALSE(r.contact);
  EXPECT_FALSE(r.arrived);
  EXPECT_EQ(r.last_status, ControlStatus::kBlocked);
  EXPECT_LT(chair.pose.x(), 4.0 - kChair.front);
  EXPECT_GT(chair.pose.x(), 1.5);  // it did drive up to the wall
  // Stopped: one more step says blocked with a zero command.
  ControlInput in;
  in.now = TimeFromSeconds(chair.time);
  in.map_T_base = chair.pose;
  in.local_costmap = &s.map;
  const ControlOutput out = controller.Step(in);
  EXPECT_EQ(out.status, ControlStatus::kBlocked);
  EXPECT_TRUE(out.command.IsZero());
  EXPECT_NEAR(chair.velocity.linear, 0.0, 1e-6);
}

TEST(LocalControllerLoopTest, DrivesOnWhenStartedNearerToAWallThanItsMargin) {
  // A wall along the path nearer to the chair's side than footprint_padding (5 cm), not
  // touching it: a leaf brushed past in a doorway. Every padded rollout starts in collision; the
  // chair must still drive on (no nearer to the wall), not stand there blocked for good.
  for (const double y : {-0.005, 0.01}) {  // a 5 cm and a 3.5 cm gap to the wall's cells
    SCOPED_TRACE(y);
    Scenario s{PolylinePath({{0, y}, {4, y}}, 0.0), Pose2(0, y, 0)};
    for (double x = -1.0; x <= 5.0; x += 0.05) {
      s.map.at(*s.map.WorldToCell({x, 0.375})) = costmap::kLethalCost;
    }
    ExpectArrivedCleanly(Drive(s), 0.05);
  }
}

// The fastest the chair went while its base was within [x0, x1], driving a 2.2 m corridor
// along y = 0 whose north wall has a doorway at [gap0, gap1] (none when gap0 >= gap1).
double TopSpeedBetween(double x0, double x1, double gap0, double gap1) {
  Costmap map = FreeMap();
  for (double x = -3.0; x <= 11.5; x += 0.05) {
    map.at(*map.WorldToCell({x, -1.1})) = costmap::kLethalCost;
    if (x < gap0 || x > gap1) map.at(*map.WorldToCell({x, 1.1})) = costmap::kLethalCost;
  }
  LocalController controller(LocalControllerOptions{}, kChair);
  controller.SetPath(PolylinePath({{0, 0}, {10, 0}}, 0.0));
  ChairSim chair;
  double top = 0;
  for (int step = 0; step < 200; ++step) {
    ControlInput in;
    in.now = TimeFromSeconds(chair.time);
    in.map_T_base = chair.pose;
    in.velocity = chair.velocity;
    in.local_costmap = &map;
    chair.Command(controller.Step(in).command);
    chair.Advance(0.1, [&](const Pose2& pose) {
      if (pose.x() >= x0 && pose.x() <= x1) top = std::max(top, chair.velocity.linear);
    });
  }
  return top;
}

TEST(LocalControllerLoopTest, PassesADoorwayBesideThePathSlowlyEnoughToStopForSomeone) {
  const LocalControllerOptions o;
  // From 1 m before the doorway's near edge until past it: someone may step out (the speed
  // the drive follows lags the command by its latency and acceleration, a few cm/s).
  const double doorway = TopSpeedBetween(4.0, 6.0, 5.0, 5.9);
  EXPECT_LE(doorway, o.blind_edge_speed + 0.05);
  // The same stretch of a plain corridor near cruising speed.
  const double plain = TopSpeedBetween(4.0, 6.0, 0.0, 0.0);
  EXPECT_GT(plain, 0.85);
  EXPECT_LT(doorway, 0.75 * plain);
}

TEST(LocalControllerLoopTest, CopesWithTheFactoryControllersWorstLatency) {
  // 400 ms from command to wheels, compensated by a controller told so.
  LocalControllerOptions options;
  options.latency_s = 0.4;
  for (Scenario s : {Scenario{PolylinePath({{0, 0}, {4, 0}, {4, 4}}, kPi / 2), Pose2(0, 0, 0)},
                     Scenario{PolylinePath({{0, 0}, {3, 0}}, -kPi / 2), Pose2(0, 0, 0)}}) {
    LocalController controller(options, kChair);
    controller.SetPath(s.path);
    ChairSim chair;
    chair.latency = 0.4;
    ExpectArrivedCleanly(RunClosedLoop(controller, chair, s.map, kChair, 600), 0.35);
  }
}

// --- single steps ---

ControlInput At(double t, const Pose2& pose, const Costmap* map) {
  ControlInput in;
  in.now = TimeFromSeconds(t);
  in.map_T_base = pose;
  in.local_costmap = map;
  return in;
}

TEST(LocalControllerTest, NoPathMeansNoPathAndZero) {
  const Costmap map = FreeMap();
  LocalController c(LocalControllerOptions{}, kChair);
  ControlOutput out = c.Step(At(0, Pose2(), &map));
  EXPECT_EQ(out.status, ControlStatus::kNoPath);
  EXPECT_TRUE(out.command.IsZero());
  EXPECT_EQ(ControlStatusCode(out.status), "no_path");
  c.SetPath({});
  EXPECT_EQ(c.Step(At(0.1, Pose2(), &map)).status, ControlStatus::kNoPath);
}

TEST(LocalControllerTest, NoCostmapIsBlocked) {
  LocalController c(LocalControllerOptions{}, kChair);
  c.SetPath(PolylinePath({{0, 0}, {3, 0}}, 0));
  const ControlOutput out = c.Step(At(0, Pose2(), nullptr));
  EXPECT_EQ(out.status, ControlStatus::kBlocked);
  EXPECT_TRUE(out.command.IsZero());
}

TEST(LocalControllerTest, PredictsThePoseAfterTheLatencyFromCommandsInFlight) {
  const Costmap map = FreeMap();
  LocalController c(LocalControllerOptions{}, kChair);
  c.SetPath(PolylinePath({{0, 0}, {8, 0}}, 0));
  // The chair stands still while the first commands are in flight: the prediction moves on.
  double t = 0;
  ControlOutput out;
  for (int i = 0; i < 10; ++i, t += 0.1) out = c.Step(At(t, Pose2(), &map));
  ASSERT_GT(out.command.linear, 0.2);
  // Commands sent in the last 0.25 s take effect before now + 0.25 s: the predicted x is the
  // integral of the commands sent 0.25..0 s ago over their effective time.
  EXPECT_GT(out.predicted_pose.x(), 0.05);
  EXPECT_LT(out.predicted_pose.x(), 0.25 * out.command.linear + 1e-6);
}

TEST(LocalControllerTest, RecordSentRestartsTheWindowFromWhatWasSent) {
  const Costmap map = FreeMap();
  LocalController c(LocalControllerOptions{}, kChair);
  c.SetPath(PolylinePath({{0, 0}, {8, 0}}, 0));
  double t = 0;
  for (int i = 0; i < 20; ++i, t += 0.1) c.Step(At(t, Pose2(), &map));
  c.RecordSent(Twist{});  // the safety gate zeroed the last command
  const ControlOutput out = c.Step(At(t, Pose2(), &map));
  EXPECT_LE(out.command.linear, c.options().max_accel * c.options().control_period_s + 1e-9);
}

TEST(LocalControllerTest, ArrivalSurvivesAReplanToTheSameGoal) {
  const Costmap map = FreeMap();
  LocalController c(LocalControllerOptions{}, kChair);
  c.SetPath(PolylinePath({{0, 0}, {0.05, 0}}, 0));
  ControlOutput out;
  for (int i = 0; i < 5; ++i) out = c.Step(At(0.1 * i, Pose2(), &map));
  ASSERT_EQ(out.status, ControlStatus::kArrived);
  c.SetPath(PolylinePath({{0.01, 0}, {0.05, 0}}, 0));
  EXPECT_EQ(c.Step(At(1.0, Pose2(), &map)).status, ControlStatus::kArrived);
  c.SetPath(PolylinePath({{0, 0}, {3, 0}}, 0));  // a new goal
  EXPECT_EQ(c.Step(At(1.1, Pose2(), &map)).status, ControlStatus::kFollowing);
}

TEST(LocalControllerTest, OptionsValidation) {
  EXPECT_TRUE(LocalControllerOptions{}.Validate().ok());
  LocalControllerOptions o;
  o.rotate_done_angle = 1.2;  // above rotate_in_place_angle: no hysteresis
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.linear_samples = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.max_speed = 2.5;  // faster than the chair
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace autochair::nav::planning
