// The real OpenNI2 device layer, on a machine without a camera (CI): OpenNI2 initialises, a
// missing camera is the typed "camera_not_found" error and the camera reports it, never a crash.
#include <OpenNI.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hw/openni2/openni2_camera.h"

namespace autochair::hw::openni2 {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Skips when a camera is plugged in (a developer's machine): these tests are about its absence.
bool CameraPresent() {
  if (openni::OpenNI::initialize() != openni::STATUS_OK) return false;
  openni::Array<openni::DeviceInfo> list;
  openni::OpenNI::enumerateDevices(&list);
  const bool present = list.getSize() > 0;
  openni::OpenNI::shutdown();
  return present;
}

TEST(OpenNi2DeviceTest, TheBuildHasOpenNi2AndItInitialises) {
  EXPECT_TRUE(OpenNi2Available());
  auto backend = MakeOpenNi2Backend();
  ASSERT_TRUE(backend.ok()) << backend.status().ToString();
  // Twice in one process (a reopened camera, a second test): initialise/shutdown balance.
  auto again = MakeOpenNi2Backend();
  ASSERT_TRUE(again.ok()) << again.status().ToString();
}

TEST(OpenNi2DeviceTest, OpeningWithNoCameraIsCameraNotFound) {
  if (CameraPresent()) GTEST_SKIP() << "an OpenNI2 camera is plugged in";
  auto backend = MakeOpenNi2Backend();
  ASSERT_TRUE(backend.ok()) << backend.status().ToString();
  auto any = (*backend)->Open(OpenNi2CameraOptions{});
  ASSERT_FALSE(any.ok());
  EXPECT_EQ(any.status().code(), "camera_not_found");
  EXPECT_THAT(any.status().message(), StartsWith("camera not found: OpenNI2 sees no device"));
  OpenNi2CameraOptions by_uri;
  by_uri.uri = "1d27/0601@9/9";
  auto named = (*backend)->Open(by_uri);
  ASSERT_FALSE(named.ok());
  EXPECT_EQ(named.status().code(), "camera_not_found");
  // Reading or closing a device that never opened is an error or nothing, not a crash.
  (*backend)->Close();
  auto read = (*backend)->ReadFrame(std::chrono::milliseconds(10), [](const DeviceFrame&) {
    ADD_FAILURE() << "no frame can come";
  });
  EXPECT_FALSE(read.ok());
  EXPECT_FALSE((*backend)->Disconnected());
}

TEST(OpenNi2DeviceTest, TheCameraReportsItIsMissingAndKeepsTrying) {
  if (CameraPresent()) GTEST_SKIP() << "an OpenNI2 camera is plugged in";
  OpenNi2CameraOptions options;
  options.reconnect_s = 0.2;
  auto camera = OpenOpenNi2Camera(options);
  ASSERT_TRUE(camera.ok()) << camera.status().ToString();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while ((*camera)->status().detail.find("camera not found") == std::string::npos &&
         std::chrono::steady_clock::now() < end) {
    EXPECT_FALSE((*camera)->Poll(nav::Time{}).has_value());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const CameraStatus s = (*camera)->status();
  EXPECT_FALSE(s.connected);
  EXPECT_THAT(s.detail, StartsWith("camera not found: OpenNI2 sees no device"));
  EXPECT_THAT(s.detail, HasSubstr("retrying every 0.2 s"));
  EXPECT_EQ((*camera)->name(), "openni2-camera");
  camera->reset();  // stops the worker and shuts OpenNI2 down cleanly
}

}  // namespace
}  // namespace autochair::hw::openni2
