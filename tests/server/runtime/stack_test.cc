#include "server/runtime/stack.h"

#include <gtest/gtest.h>

#include <fstream>

#include "nav/core/clock.h"
#include "server/runtime/lockstep_runner.h"

namespace autochair::server {
namespace {

// Stands in for the navigation stack: asks for a fixed velocity, refreshed every tick until
// `until_s`, after which it goes silent (as a crashed planner would).
class ConstantVelocityStage final : public Stage {
 public:
  ConstantVelocityStage(nav::Twist twist, double until_s) : twist_(twist), until_s_(until_s) {}
  std::string_view name() const override { return "constant-velocity"; }
  void Step(const TickContext& tick, RuntimeState& state) override {
    if (nav::ToSeconds(tick.now) <= until_s_)
      state.cmd_vel = nav::Stamped<nav::Twist>{tick.now, twist_};
  }

 private:
  nav::Twist twist_;
  double until_s_;
};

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

// The default stack (simulated camera and drive) in lockstep, in the room.
struct SimStack {
  explicit SimStack(double until_s = 1e9) : runtime(cfg.runtime, clock) {
    cfg.sim.world = RoomWorldFile();
    runtime.AddStage(std::make_unique<ConstantVelocityStage>(nav::Twist{0.4, 0.2}, until_s));
    auto d = BuildStack(cfg, runtime, clock.Now());
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (d.ok()) devices = *d;
  }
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
  run.runtime.Post(ResumeCommand{"unit"});
  runner.RunFor(std::chrono::seconds(1));
  EXPECT_NE(run.runtime.state().joystick, (hw::JoystickCommand{}));
}

TEST(StackTest, AStaleVelocityCommandStopsTheChair) {
  SimStack run(/*until_s=*/2.0);
  ASSERT_TRUE(run.devices);
  LockstepRunner runner(run.runtime, run.clock);
  runner.RunFor(std::chrono::milliseconds(2300));
  EXPECT_NE(run.runtime.state().joystick, (hw::JoystickCommand{}));
  runner.RunFor(std::chrono::milliseconds(100));  // 2.4 s: the last command is 400 ms old
  EXPECT_EQ(run.runtime.state().joystick, (hw::JoystickCommand{}));
}

}  // namespace
}  // namespace autochair::server
