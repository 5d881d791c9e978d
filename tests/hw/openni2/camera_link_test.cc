#include "hw/openni2/camera_link.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/hw/openni2/fake_device.h"

namespace autochair::hw::openni2 {
namespace {

using testing::EncodeAsDevice;
using testing::Encoding;
using testing::FakeCamera;
using ::testing::HasSubstr;
using testing::RecordedFrame;
using ::testing::StartsWith;

constexpr auto kWait = std::chrono::milliseconds(50);

struct Rig {
  Rig() : camera(&clock), link(Options(), camera.MakeBackend(), clock) {}
  static OpenNi2CameraOptions Options() {
    OpenNi2CameraOptions o;
    o.reconnect_s = 2.0;
    o.frame_timeout_s = 1.0;
    return o;
  }
  // Steps for `seconds` of the manual clock: a closed link idles in read-wait steps (as the
  // camera's worker does), a streaming one advances the clock through its reads.
  void Run(double seconds) {
    const nav::Time end = clock.Now() + nav::FromSeconds(seconds);
    while (clock.Now() < end) {
      const nav::Time before = clock.Now();
      link.Step(kWait);
      if (clock.Now() == before) clock.Advance(kWait);
    }
  }
  nav::ManualClock clock{nav::TimeFromSeconds(1000.0)};
  FakeCamera camera;
  CameraLink link;
};

TEST(CameraLinkTest, AMissingCameraIsRetriedEveryReconnectPeriodAndSaysSo) {
  Rig rig;
  rig.camera.Plug(false);
  EXPECT_FALSE(rig.link.status().connected);
  rig.Run(0.01);
  EXPECT_EQ(rig.link.open_attempts(), 1u);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_FALSE(rig.link.status().connected);
  EXPECT_EQ(rig.link.status().detail,
            "camera not found: OpenNI2 sees no device; retrying every 2 s");
  rig.Run(5.0);  // attempts at 0, 2 and 4 s: not more often
  EXPECT_EQ(rig.link.open_attempts(), 3u);
  EXPECT_FALSE(rig.link.TakeFrame().has_value());
  EXPECT_EQ(rig.camera.opens(), 0);
}

TEST(CameraLinkTest, APluggedCameraStreamsConvertedFramesWithItsIntrinsics) {
  Rig rig;
  rig.camera.SetFreeRunning(true);
  rig.Run(0.01);
  ASSERT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  EXPECT_TRUE(rig.link.status().connected);
  EXPECT_EQ(rig.link.status().detail, "");
  rig.link.Step(kWait);
  auto frame = rig.link.TakeFrame();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->depth_mm, RecordedFrame(0).depth_mm);
  EXPECT_NEAR(frame->intrinsics.fx, testing::PrimeSenseIntrinsics().fx, 1e-9);
  EXPECT_NEAR(frame->intrinsics.fy, testing::PrimeSenseIntrinsics().fy, 1e-9);
  EXPECT_LE(frame->stamp, rig.clock.Now());
  EXPECT_FALSE(rig.link.TakeFrame().has_value());  // taken
  // Frames not taken are replaced by newer ones.
  rig.link.Step(kWait);
  rig.link.Step(kWait);
  auto newest = rig.link.TakeFrame();
  ASSERT_TRUE(newest.has_value());
  EXPECT_EQ(newest->depth_mm, RecordedFrame(2).depth_mm);
  EXPECT_GT(newest->stamp, frame->stamp);
  EXPECT_EQ(rig.link.status().frames, 3u);
}

TEST(CameraLinkTest, UnplugClosesReportsAndReconnectsWhenThePlugIsBack) {
  Rig rig;
  rig.camera.SetFreeRunning(true);
  rig.Run(0.5);
  ASSERT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  auto before = rig.link.TakeFrame();
  ASSERT_TRUE(before.has_value());

  // The driver reports the unplug.
  rig.camera.Plug(false);
  rig.camera.FireDisconnect();
  rig.link.Step(kWait);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_FALSE(rig.link.status().connected);
  EXPECT_EQ(rig.link.status().detail, "camera unplugged, retrying every 2 s");
  EXPECT_EQ(rig.camera.closes(), 1);
  EXPECT_FALSE(rig.camera.is_open());
  // While it is gone: no frames, retries every 2 s, and the reason stays "unplugged".
  rig.Run(4.5);
  EXPECT_EQ(rig.link.open_attempts(), 3u);  // the first open, then at 2 s and 4 s after
  EXPECT_FALSE(rig.link.TakeFrame().has_value());
  EXPECT_EQ(rig.link.status().detail, "camera unplugged, retrying every 2 s");

  // Plugged back: opened at the next retry, frames again, stamps still increasing.
  rig.camera.Plug(true);
  rig.Run(2.0);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  EXPECT_TRUE(rig.link.status().connected);
  EXPECT_EQ(rig.link.status().detail, "");
  EXPECT_EQ(rig.camera.opens(), 2);
  auto after = rig.link.TakeFrame();
  ASSERT_TRUE(after.has_value());
  EXPECT_GT(after->stamp, before->stamp);
  EXPECT_EQ(rig.link.losses(), 1u);
}

TEST(CameraLinkTest, ACameraThatStopsSendingIsReopenedAfterTheFrameTimeout) {
  Rig rig;
  rig.camera.SetFreeRunning(true);
  rig.Run(0.3);
  ASSERT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  // Unplugged without the driver noticing: the stream just stops.
  rig.camera.SetFreeRunning(false);
  rig.Run(0.9);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kStreaming);  // within the timeout
  rig.Run(0.2);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_THAT(rig.link.status().detail, StartsWith("camera sent no frame for 1 s"));
  EXPECT_THAT(rig.link.status().detail, HasSubstr("retrying every 2 s"));
  // Reopened 2 s later (the fake still "finds" it): a wedged stream is restarted.
  rig.camera.SetFreeRunning(true);
  rig.Run(2.1);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  EXPECT_EQ(rig.camera.opens(), 2);
}

TEST(CameraLinkTest, BadFramesAreCountedAndNamedThenTheCameraIsReopened) {
  Rig rig;
  rig.Run(0.01);
  ASSERT_EQ(rig.link.state(), CameraLink::State::kStreaming);
  // The device streams QVGA although VGA was asked for.
  nav::RgbdFrame qvga = RecordedFrame(0);
  qvga.intrinsics.width = 320;
  qvga.intrinsics.height = 240;
  qvga.depth_mm.resize(320 * 240);
  qvga.rgb.clear();
  for (int i = 0; i < 40; ++i) {
    Encoding e;
    e.timestamp_us = 1'000'000 + 33'333ull * i;
    rig.camera.Queue(EncodeAsDevice(qvga, e));
  }
  rig.link.Step(kWait);
  EXPECT_TRUE(rig.link.status().connected);
  EXPECT_EQ(rig.link.status().detail, "wrong frame size 320x240, expected 640x480");
  EXPECT_EQ(rig.link.status().errors, 1u);
  EXPECT_FALSE(rig.link.TakeFrame().has_value());
  rig.Run(1.1);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_THAT(rig.link.status().detail,
              StartsWith("wrong frame size 320x240, expected 640x480; no valid frame for 1 s"));
  EXPECT_GT(rig.link.status().errors, 25u);
}

TEST(CameraLinkTest, ACameraThatCannotBeOpenedSaysWhy) {
  Rig rig;
  rig.camera.SetOpenError(nav::Status::Error(
      "camera_open_failed", "camera found but cannot be opened (permission denied)"));
  rig.Run(0.01);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_EQ(rig.link.status().detail,
            "camera found but cannot be opened (permission denied); retrying every 2 s");
  rig.camera.SetOpenError(nav::Status::Ok());
  rig.camera.SetFreeRunning(true);
  rig.Run(2.1);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kStreaming);
}

TEST(CameraLinkTest, AStreamErrorReopens) {
  Rig rig;
  rig.camera.SetFreeRunning(true);
  rig.Run(0.2);
  rig.camera.SetReadError(nav::Status::Error("camera_stream", "waiting for depth failed: xyz"));
  rig.link.Step(kWait);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_THAT(rig.link.status().detail, HasSubstr("waiting for depth failed: xyz"));
  rig.Run(2.1);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kStreaming);
}

TEST(CameraLinkTest, AFieldOfViewThatMakesNoSenseKeepsTheCameraClosed) {
  Rig rig;
  rig.camera.setup().fov = {0.0, 0.0};
  rig.Run(0.01);
  EXPECT_EQ(rig.link.state(), CameraLink::State::kClosed);
  EXPECT_THAT(rig.link.status().detail, HasSubstr("field of view"));
  EXPECT_FALSE(rig.camera.is_open());
}

TEST(CameraLinkTest, ShutdownClosesTheDeviceAndStopsRetrying) {
  Rig rig;
  rig.camera.SetFreeRunning(true);
  rig.Run(0.1);
  ASSERT_TRUE(rig.camera.is_open());
  rig.link.Shutdown();
  EXPECT_FALSE(rig.camera.is_open());
  EXPECT_FALSE(rig.link.next_open().has_value());
  rig.Run(5.0);
  EXPECT_EQ(rig.camera.opens(), 1);
}

}  // namespace
}  // namespace autochair::hw::openni2
