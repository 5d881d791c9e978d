#include "server/runtime/async_sim_camera.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <thread>

#include "hw/sim/sim_devices.h"
#include "server/config/config.h"
#include "server/runtime/devices.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server {
namespace {

constexpr std::uint64_t kSeed = 7;
const nav::Time kStart = nav::TimeFromSeconds(100.0);

std::unique_ptr<hw::sim::Simulator> OfficeSim() {
  hw::sim::SimulatorOptions options;  // the bundled office, seed 1
  auto sim = hw::sim::MakeSimulator(options, nav::ChairModel{}, kStart);
  EXPECT_TRUE(sim.ok()) << sim.status().ToString();
  return std::move(sim).value();
}

// Polls like a tick at `t` (s after the start): the world first, then the camera; then lets
// the render thread finish, so the next poll sees the frame.
std::optional<nav::RgbdFrame> TickAt(hw::sim::Simulator& sim, AsyncSimCamera& camera, double t) {
  const nav::Time now = kStart + nav::FromSeconds(t);
  sim.AdvanceTo(now);
  auto frame = camera.Poll(now);
  camera.WaitUntilIdle();
  return frame;
}

TEST(AsyncSimCameraTest, DeliversACaptureAtTheNextPollRenderedAsTheSimulatorWould) {
  auto sim = OfficeSim();
  // The chair moves, so a frame rendered at the wrong moment would differ.
  sim->SetJoystick({60, 30}, kStart);
  AsyncSimCamera camera(*sim, 10.0, kSeed, {});
  sim->AdvanceTo(kStart + nav::FromSeconds(0.3));
  const nav::Pose2 pose = sim->true_pose();
  const auto people = sim->PeopleAt(sim->elapsed_s());
  EXPECT_FALSE(camera.Poll(sim->now()).has_value()) << "nothing was captured before";
  camera.WaitUntilIdle();
  EXPECT_EQ(camera.status().frames, 0u);

  auto frame = TickAt(*sim, camera, 0.4);
  ASSERT_TRUE(frame.has_value());
  EXPECT_NEAR(nav::ToSeconds(frame->stamp - kStart), 0.3, 1e-6) << "stamped at its capture";
  EXPECT_EQ(frame->sequence, 0u);
  const auto expected = sim->camera().Render(pose, people, frame->stamp, kSeed, 0);
  EXPECT_EQ(frame->depth_mm, expected.frame.depth_mm);
  EXPECT_EQ(frame->rgb, expected.frame.rgb);
  EXPECT_EQ(camera.status().frames, 1u);
  EXPECT_GT(camera.last_render_ms(), 0.0);
}

TEST(AsyncSimCameraTest, CapturesOnTheCameraScheduleAndSkipsMissedOnes) {
  auto sim = OfficeSim();
  AsyncSimCamera camera(*sim, 10.0, kSeed, {});
  std::vector<double> stamps;
  // Ticks at 20 Hz for 1 s: a capture every other tick (0, 0.1, ..., 0.9 s).
  for (int i = 0; i <= 20; ++i) {
    if (auto f = TickAt(*sim, camera, 0.05 * i))
      stamps.push_back(nav::ToSeconds(f->stamp - kStart));
  }
  ASSERT_EQ(stamps.size(), 10u);
  for (std::size_t k = 0; k < stamps.size(); ++k) EXPECT_NEAR(stamps[k], 0.1 * k, 1e-9);
  // A late tick (0.9 s -> 1.35 s) takes one capture now, not the ones it missed.
  (void)TickAt(*sim, camera, 1.35);
  auto f = TickAt(*sim, camera, 1.36);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(nav::ToSeconds(f->stamp - kStart), 1.35, 1e-9);
  EXPECT_EQ(f->sequence, 11u);
  EXPECT_FALSE(TickAt(*sim, camera, 1.38).has_value()) << "the next capture is due at 1.4 s";
  EXPECT_EQ(camera.dropped(), 0u);
}

TEST(AsyncSimCameraTest, AnUnpluggedCameraDeliversNothing) {
  auto sim = OfficeSim();
  AsyncSimCamera camera(*sim, 10.0, kSeed, {});
  camera.SetUnplugged(true);
  for (int i = 0; i <= 5; ++i) EXPECT_FALSE(TickAt(*sim, camera, 0.1 * i).has_value());
  EXPECT_FALSE(camera.status().connected);
  EXPECT_EQ(camera.status().frames, 0u);
  camera.SetUnplugged(false);
  EXPECT_TRUE(camera.status().connected);
  EXPECT_TRUE(TickAt(*sim, camera, 0.6).has_value());
  EXPECT_EQ(camera.status().frames, 1u);
}

TEST(AsyncSimCameraTest, OnlyTheSimulatedCameraIsReplaced) {
  Config config;
  auto devices = OpenDevices(config, kStart);
  ASSERT_TRUE(devices.ok()) << devices.status().ToString();
  EXPECT_EQ((*devices)->camera->name(), "sim-camera");
  EXPECT_TRUE(UseAsyncSimCamera(**devices, config.sim, {}));
  EXPECT_EQ((*devices)->camera->name(), "sim-camera-async");
  EXPECT_FALSE(UseAsyncSimCamera(**devices, config.sim, {})) << "already real-time";
  Devices no_sim;  // e.g. a replayed camera on a serial drive
  EXPECT_FALSE(UseAsyncSimCamera(no_sim, config.sim, {}));
}

TEST(ThreadPriorityTest, SetsTheCallingThreadOnly) {
  const int before = getpriority(PRIO_PROCESS, 0);
  int inside = 0;
  nav::Status status;
  // Lowering the priority is always allowed.
  std::thread t([&] {
    status = SetThreadPriority({0, before + 3 > 19 ? 19 : before + 3});
    inside = getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
  });
  t.join();
  EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(inside, before + 3 > 19 ? 19 : before + 3);
  EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))), before);
}

TEST(ThreadPriorityTest, RealTimeIsGrantedOrTheFallbackIsSaid) {
  nav::Status status;
  int policy = -1;
  std::thread t([&] {
    status = SetThreadPriority({1, 0});
    sched_param param{};
    (void)pthread_getschedparam(pthread_self(), &policy, &param);
  });
  t.join();
  if (status.ok()) {
    EXPECT_EQ(policy, SCHED_FIFO);
  } else {
    EXPECT_NE(status.message().find("refused"), std::string::npos) << status.ToString();
    EXPECT_EQ(policy, SCHED_OTHER);
  }
}

}  // namespace
}  // namespace autochair::server
