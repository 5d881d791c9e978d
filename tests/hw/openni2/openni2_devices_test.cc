// Camera "openni2" in the server: the config section, OpenDevices, and what /readyz says while
// the camera is missing (the device layer is a fake here; openni2_device_test.cc covers the
// real one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hw/openni2/openni2_camera.h"
#include "hw/sim/sim_devices.h"
#include "server/config/config.h"
#include "server/runtime/devices.h"
#include "server/runtime/stages/device_stages.h"
#include "tests/hw/openni2/fake_device.h"
#include "tests/server/api/api_fixture.h"

namespace autochair::server {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(OpenNi2ConfigTest, TheSectionParsesOrTheBuildSaysItHasNoOpenNi2) {
  auto c = ParseConfig(R"({"devices": {"camera": "openni2",
                                       "openni2": {"width": 320, "height": 240, "fps": 60}}})",
                       "x.json");
  if (hw::openni2::OpenNi2Available()) {
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    EXPECT_EQ(c->devices.camera, "openni2");
    EXPECT_EQ(c->devices.openni2.width, 320);
    EXPECT_EQ(c->devices.openni2.fps, 60);
  } else {
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.status().code(), "invalid_config");
    EXPECT_THAT(c.status().message(), HasSubstr("camera \"openni2\": this build has no OpenNI2"));
  }
  auto unknown = ParseConfig(R"({"devices": {"openni2": {"serial": "x"}}})", "x.json");
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.status().message(), HasSubstr("x.json: devices.openni2.serial: unknown key"));
  auto other = ParseConfig(R"({"devices": {"camera": "kinect"}})", "x.json");
  ASSERT_FALSE(other.ok());
  EXPECT_THAT(other.status().message(), HasSubstr("\"openni2\""));  // listed as a choice
  // The printed config carries the section with its defaults.
  auto defaults = ParseConfig("{}", "x.json");
  ASSERT_TRUE(defaults.ok());
  EXPECT_THAT(ConfigToJson(*defaults), HasSubstr("\"frame_timeout_s\""));
}

TEST(OpenNi2ConfigTest, OpenDevicesOpensTheCameraEvenWithoutADevice) {
  if (!hw::openni2::OpenNi2Available()) GTEST_SKIP() << "built without OpenNI2";
  Config config;
  config.devices.camera = "openni2";
  config.devices.openni2.reconnect_s = 0.2;
  auto devices = OpenDevices(config, nav::Time{});
  ASSERT_TRUE(devices.ok()) << devices.status().ToString();
  EXPECT_EQ((*devices)->camera->name(), "openni2-camera");
  EXPECT_NE((*devices)->simulator, nullptr);  // drive "sim" still needs the simulated chair
}

// /readyz and the status faults while the camera is missing, through the runtime's sensor
// stage, as autochaird runs it.
class OpenNi2ReadyzTest : public api::ApiFixture {};

TEST_F(OpenNi2ReadyzTest, AMissingCameraFailsReadyzWithTheReason) {
  hw::sim::SimulatorOptions sim_options;
  sim_options.camera.render_rgb = false;
  auto sim = hw::sim::MakeSimulator(sim_options, nav::ChairModel{}, clock_.Now());
  ASSERT_TRUE(sim.ok());
  auto devices = std::make_shared<Devices>();
  devices->simulator = std::move(sim).value();
  devices->drive = std::make_unique<hw::sim::SimDrive>(*devices->simulator);
  hw::openni2::testing::FakeCamera fake(nullptr);
  fake.Plug(false);
  hw::openni2::OpenNi2CameraOptions options;
  options.reconnect_s = 0.1;
  nav::WallClock wall;
  auto camera = std::make_unique<hw::openni2::OpenNi2Camera>(options, fake.MakeBackend(), wall);
  hw::openni2::OpenNi2Camera* cam = camera.get();
  devices->camera = std::move(camera);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (cam->status().detail.find("camera not found") == std::string::npos &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  runtime_->AddStage(std::make_unique<SensorStage>(devices, nav::ChairModel{}));
  clock_.Advance(std::chrono::milliseconds(100));
  runtime_->Tick();

  const auto ready = Json(Call(http::verb::get, "/readyz", ""));
  EXPECT_EQ(ready["status"], "fail");
  const auto& check = ready["checks"]["camera"][0];
  EXPECT_EQ(check["status"], "fail");
  EXPECT_EQ(check["output"], "camera not found: OpenNI2 sees no device; retrying every 0.1 s");

  const auto status = Json(Call(http::verb::get, "/api/v1/status", viewer_));
  bool listed = false;
  for (const auto& f : status["faults"]) {
    if (f["code"] == "camera_disconnected") {
      listed = true;
      EXPECT_THAT(f["message"].get<std::string>(), StartsWith("camera not found"));
    }
  }
  EXPECT_TRUE(listed) << status.dump();

  // Unplugged after streaming: the reason says so.
  fake.SetFreeRunning(true);
  fake.Plug(true);
  const auto end2 = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!cam->status().connected && std::chrono::steady_clock::now() < end2) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(cam->status().connected);
  fake.Plug(false);
  fake.FireDisconnect();
  const auto end3 = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (cam->status().connected && std::chrono::steady_clock::now() < end3) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  clock_.Advance(std::chrono::milliseconds(100));
  runtime_->Tick();
  const auto gone = Json(Call(http::verb::get, "/readyz", ""));
  EXPECT_EQ(gone["checks"]["camera"][0]["status"], "fail");
  EXPECT_EQ(gone["checks"]["camera"][0]["output"], "camera unplugged, retrying every 0.1 s");
}

}  // namespace
}  // namespace autochair::server
