#include "hw/openni2/openni2_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/hw/openni2/fake_device.h"

namespace autochair::hw::openni2 {
namespace {

using testing::FakeCamera;
using ::testing::HasSubstr;
using SteadyClock = std::chrono::steady_clock;

OpenNi2CameraOptions FastOptions() {
  OpenNi2CameraOptions o;
  o.reconnect_s = 0.1;
  o.frame_timeout_s = 0.3;
  return o;
}

// Polls like the 10 Hz tick until `done` holds or `limit` passes; returns whether it held.
template <class Pred>
bool PollUntil(OpenNi2Camera& camera, const nav::Clock& clock, Pred done,
               std::chrono::milliseconds limit = std::chrono::milliseconds(3000)) {
  const auto end = SteadyClock::now() + limit;
  while (SteadyClock::now() < end) {
    if (done(camera.Poll(clock.Now()))) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(OpenNi2CameraTest, DeliversFramesFromItsWorkerAndPollNeverWaits) {
  nav::WallClock clock;
  FakeCamera fake(nullptr);  // real time: the fake sleeps while "waiting" for frames
  fake.SetFreeRunning(true);
  OpenNi2Camera camera(FastOptions(), fake.MakeBackend(), clock);
  std::optional<nav::RgbdFrame> got;
  ASSERT_TRUE(PollUntil(camera, clock, [&](std::optional<nav::RgbdFrame> f) {
    if (f) got = std::move(f);
    return got.has_value();
  }));
  EXPECT_EQ(got->sequence, 0u);
  EXPECT_TRUE(got->HasConsistentSize());
  EXPECT_LE(got->stamp, clock.Now());
  EXPECT_TRUE(camera.status().connected);
  EXPECT_EQ(camera.status().frames, 1u);
  // Poll takes the slot or returns at once: never a read's wait (50 ms).
  for (int i = 0; i < 20; ++i) {
    const auto t = SteadyClock::now();
    (void)camera.Poll(clock.Now());
    EXPECT_LT(SteadyClock::now() - t, std::chrono::milliseconds(5));
  }
}

TEST(OpenNi2CameraTest, AMissingCameraIsReportedAndPicksUpWhenPlugged) {
  nav::WallClock clock;
  FakeCamera fake(nullptr);
  fake.Plug(false);
  fake.SetFreeRunning(true);
  OpenNi2Camera camera(FastOptions(), fake.MakeBackend(), clock);
  ASSERT_TRUE(PollUntil(camera, clock, [&](const std::optional<nav::RgbdFrame>& f) {
    EXPECT_FALSE(f.has_value());
    return camera.status().detail.find("camera not found") != std::string::npos;
  }));
  EXPECT_FALSE(camera.status().connected);
  EXPECT_THAT(camera.status().detail, HasSubstr("retrying every 0.1 s"));
  fake.Plug(true);
  ASSERT_TRUE(PollUntil(camera, clock,
                        [](const std::optional<nav::RgbdFrame>& f) { return f.has_value(); }));
  EXPECT_TRUE(camera.status().connected);
}

TEST(OpenNi2CameraTest, UnplugAndReplugWhilePolling) {
  nav::WallClock clock;
  FakeCamera fake(nullptr);
  fake.SetFreeRunning(true);
  OpenNi2Camera camera(FastOptions(), fake.MakeBackend(), clock);
  ASSERT_TRUE(PollUntil(camera, clock,
                        [](const std::optional<nav::RgbdFrame>& f) { return f.has_value(); }));
  fake.Plug(false);
  fake.FireDisconnect();
  ASSERT_TRUE(PollUntil(camera, clock, [&](const std::optional<nav::RgbdFrame>&) {
    return !camera.status().connected;
  }));
  EXPECT_EQ(camera.status().detail, "camera unplugged, retrying every 0.1 s");
  // Gone: nothing is delivered (the safety gate stops the chair on the stale frame).
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  (void)camera.Poll(clock.Now());  // at most one frame captured before the unplug
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(camera.Poll(clock.Now()).has_value());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  fake.Plug(true);
  ASSERT_TRUE(PollUntil(camera, clock,
                        [](const std::optional<nav::RgbdFrame>& f) { return f.has_value(); }));
  EXPECT_TRUE(camera.status().connected);
  EXPECT_GE(fake.opens(), 2);
}

TEST(OpenNi2CameraTest, DestructionStopsTheWorkerAndClosesTheDevice) {
  nav::WallClock clock;
  FakeCamera fake(nullptr);
  fake.SetFreeRunning(true);
  auto camera = std::make_unique<OpenNi2Camera>(FastOptions(), fake.MakeBackend(), clock);
  ASSERT_TRUE(PollUntil(*camera, clock,
                        [&](const std::optional<nav::RgbdFrame>&) { return fake.is_open(); }));
  const auto t = SteadyClock::now();
  camera.reset();
  EXPECT_LT(SteadyClock::now() - t, std::chrono::milliseconds(500));  // one read wait, really
  EXPECT_FALSE(fake.is_open());
  EXPECT_EQ(fake.closes(), 1);
}

}  // namespace
}  // namespace autochair::hw::openni2
