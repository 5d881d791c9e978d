#include "server/runtime/stack.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

#include "nav/core/clock.h"
#include "server/runtime/lockstep_runner.h"

namespace autochair::server {
namespace {

// A 10 m x 10 m room with the chair in the middle: room for the circles the tests drive.
std::string RoomWorldFile() {
  // One file per test: ctest runs the tests of this file in parallel processes.
  const std::string path = ::testing::TempDir() + "/stack_test_room_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                           ".json";
  std::ofstream(path) << R"({"format": "autochair-world/1", "name": "room",
    "walls": [{"from": [0, 0], "to": [10, 0]}, {"from": [10, 0], "to": [10, 10]},
              {"from": [10, 10], "to": [0, 10]}, {"from": [0, 10], "to": [0, 0]}],
    "boxes": [{"center": [2, 2], "size": [0.5, 0.5], "z": [0, 1], "name": "crate"}],
    "starts": [{"name": "middle", "pose": [5, 5, 0]}]})";
  return path;
}

// The default stack (simulated camera and drive, navigation) in lockstep, in the room, with a
// goal 3.5 m ahead of the chair.
struct SimStack {
  SimStack() : runtime(cfg.runtime, clock) {
    cfg.sim.world = RoomWorldFile();
    auto d = BuildStack(cfg, runtime, clock.Now());
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (d.ok()) devices = *d;
    GoAhead();
  }
  void GoAhead() { runtime.Post(GoalCommand{{{nav::Pose2(8.5, 5.0, 0.0), ""}}, "test"}); }
  Config cfg;
  nav::ManualClock clock;
  Runtime runtime;
  std::shared_ptr<Devices> devices;
};

TEST(StackTest, TheDefaultStackDrivesTheSimulatedChair) {
  SimStack run;
  ASSERT_TRUE(run.devices);
  LockstepRunner(run.runtime, run.clock).RunFor(std::chrono::seconds(5));
  const RuntimeState& s = run.runtime.state();
  ASSERT_TRUE(s.frame);
  ASSERT_TRUE(s.odometry.has_value());
  EXPECT_GT(s.odometry->value.distance_m, 1.0);
  EXPECT_EQ(s.nav.mission, nav::executive::MissionState::kDriving);
  EXPECT_NE(s.joystick, (hw::JoystickCommand{}));
  ASSERT_TRUE(s.sim.has_value());
  EXPECT_EQ(s.sim->contacts, 0) << s.sim->last_contact;
  EXPECT_LT(s.now - s.frame->stamp, std::chrono::milliseconds(150));
  // Perception ran on the newest frame and the 3D memory holds the walls it saw.
  ASSERT_TRUE(s.perception);
  EXPECT_TRUE(s.perception_status.ok()) << s.perception_status.ToString();
  EXPECT_EQ(s.perception->stamp, s.frame->stamp);
  EXPECT_FALSE(s.perception->obstacle_cells.empty());
  ASSERT_TRUE(s.memory_cells);
  EXPECT_FALSE(s.memory_cells->centres.empty());
}

TEST(StackTest, TheObstacleMemoryIsInTheMapFrame) {
  // The chair starts at (5, 5) in the room; odometry starts at the identity there. In the map
  // frame the remembered walls are where the room's walls are (x = 10 ahead), not 5 m nearer.
  SimStack run;
  ASSERT_TRUE(run.devices);
  LockstepRunner(run.runtime, run.clock).RunFor(std::chrono::seconds(3));
  const RuntimeState& s = run.runtime.state();
  ASSERT_TRUE(s.memory_cells);
  ASSERT_FALSE(s.memory_cells->centres.empty());
  int east_wall = 0;
  for (const Eigen::Vector2f& c : s.memory_cells->centres) {
    const double to_wall = std::min(
        {std::abs(c.x() - 10.0f), std::abs(c.y() - 10.0f), std::abs(c.x()), std::abs(c.y())});
    EXPECT_LT(to_wall, 0.3) << c.transpose();  // nothing else stands in view of the chair
    if (std::abs(c.x() - 10.0f) < 0.3) ++east_wall;
  }
  EXPECT_GT(east_wall, 10);
}

// Hands the perception stage a disc to forget, once, when told to (as the navigation stage does
// with the ground a tracked person walked and left).
class VacateOnce final : public Stage {
 public:
  std::string_view name() const override { return "vacate-once"; }
  void Step(const TickContext&, RuntimeState& state) override {
    if (disc) state.vacated.push_back(*disc);
    disc.reset();
  }
  std::optional<nav::perception::VacatedDisc> disc;
};

TEST(StackTest, WhereSomeoneWalkedAndLeftIsForgottenByTheMemory) {
  SimStack run;
  ASSERT_TRUE(run.devices);
  auto vacate = std::make_unique<VacateOnce>();
  VacateOnce& once = *vacate;
  run.runtime.AddStage(std::move(vacate));
  LockstepRunner runner(run.runtime, run.clock);
  runner.RunFor(std::chrono::seconds(3));
  // Turned round, the chair no longer sees the east wall it remembers (as a person walking off
  // behind it would be remembered).
  run.runtime.Post(GoalCommand{{{nav::Pose2(4.0, 5.0, M_PI), ""}}, "test"});
  runner.RunFor(std::chrono::seconds(6));
  ASSERT_GT(std::abs(run.runtime.state().map_T_base->value.yaw()), 2.0);
  const auto near_east_wall = [&] {
    int n = 0;
    for (const Eigen::Vector2f& c : run.runtime.state().memory_cells->centres) {
      if (std::abs(c.x() - 10.0f) < 0.3f && std::abs(c.y() - 5.0f) < 0.4f) ++n;
    }
    return n;
  };
  ASSERT_TRUE(run.runtime.state().memory_cells);
  ASSERT_GT(near_east_wall(), 5);
  once.disc = nav::perception::VacatedDisc{{10.0, 5.0}, 0.5};
  runner.Step();  // the disc is handed over at the end of this tick ...
  runner.Step();  // ... and forgotten at the start of the next
  EXPECT_TRUE(run.runtime.state().vacated.empty());
  EXPECT_EQ(near_east_wall(), 0);
  EXPECT_FALSE(run.runtime.state().memory_cells->centres.empty());  // the rest is kept
  runner.RunFor(std::chrono::seconds(1));
  EXPECT_EQ(near_east_wall(), 0);  // out of view, it does not come back
}

TEST(StackTest, LockstepRunsAreRepeatable) {
  SimStack a, b;
  ASSERT_TRUE(a.devices && b.devices);
  LockstepRunner(a.runtime, a.clock).RunFor(std::chrono::seconds(4));
  LockstepRunner(b.runtime, b.clock).RunFor(std::chrono::seconds(4));
  EXPECT_EQ(a.runtime.state().sim->world_T_base, b.runtime.state().sim->world_T_base);
  EXPECT_EQ(a.runtime.state().odometry->value.odom_T_base,
            b.runtime.state().odometry->value.odom_T_base);
  EXPECT_EQ(a.runtime.state().frame->depth_mm, b.runtime.state().frame->depth_mm);
}

TEST(StackTest, TheEarlySampleHasThisTicksPoseBeforePerceptionAndNavigation) {
  SimStack run;
  ASSERT_TRUE(run.devices);
  std::shared_ptr<const Snapshot> sample;
  run.runtime.set_sample_listener([&](std::shared_ptr<const Snapshot> s, double) { sample = s; });
  LockstepRunner runner(run.runtime, run.clock);
  int ticks = 0, new_perception = 0;
  for (; ticks < 30; ++ticks) {
    const auto before = run.runtime.snapshot();
    sample.reset();
    runner.Step();
    ASSERT_TRUE(sample) << "no early sample in tick " << ticks;
    const RuntimeState& end = run.runtime.state();
    EXPECT_EQ(sample->state.tick, end.tick);
    // Localization has run: the pose is this tick's.
    ASSERT_TRUE(sample->state.map_T_base.has_value());
    EXPECT_EQ(sample->state.map_T_base->stamp, end.map_T_base->stamp);
    EXPECT_EQ(sample->state.map_T_base->value, end.map_T_base->value);
    // Perception and navigation have not: what they show is the previous tick's.
    EXPECT_EQ(sample->state.perception, before->state.perception);
    EXPECT_EQ(sample->state.nav.local_costmap, before->state.nav.local_costmap);
    EXPECT_EQ(sample->state.cmd_vel.has_value(), before->state.cmd_vel.has_value());
    new_perception += end.perception != sample->state.perception;
  }
  EXPECT_GT(new_perception, 0) << "perception never ran after the sample";
}

TEST(StackTest, TheEstopZeroesTheDriveAndResumeReleasesIt) {
  SimStack run;
  ASSERT_TRUE(run.devices);
  LockstepRunner runner(run.runtime, run.clock);
  runner.RunFor(std::chrono::seconds(2));
  run.runtime.Post(StopCommand{"test", "unit"});
  runner.Step();
  EXPECT_EQ(run.runtime.state().joystick, (hw::JoystickCommand{}));
  runner.RunFor(std::chrono::seconds(3));  // latency and deceleration
  EXPECT_EQ(run.runtime.state().sim->speed, 0.0);
  // The stop ended the mission: resuming releases the drive, and a new goal moves the chair.
  EXPECT_EQ(run.runtime.state().nav.mission, nav::executive::MissionState::kStopped);
  run.runtime.Post(ResumeCommand{"unit"});
  runner.RunFor(std::chrono::seconds(1));
  EXPECT_EQ(run.runtime.state().joystick, (hw::JoystickCommand{}));
  run.GoAhead();
  runner.RunFor(std::chrono::seconds(1));
  EXPECT_NE(run.runtime.state().joystick, (hw::JoystickCommand{}));
}

}  // namespace
}  // namespace autochair::server
