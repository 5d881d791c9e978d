// `autochaird calibrate-camera` as a technician runs it: the simulated chair at its start in a
// bay with open floor and a wall 2.7 m ahead of the camera, the mount read from the config and
// with --write stored back into it.
#include "server/app/calibrate_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/config/config.h"

namespace autochair::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CalibrateCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("calibrate_camera_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    world_ = root_ / "bay.json";
    // Wall face at x = 3.0 (the camera sits 0.25 m ahead of the axle, at the origin).
    std::ofstream(world_) << R"({"format": "autochair-world/1", "name": "calibration bay",
      "walls": [{"from": [3.06, -4], "to": [3.06, 4]}],
      "starts": [{"name": "bay", "pose": [0, 0, 0]}]})";
    config_ = root_ / "chair.json";
    // The keys are deliberately not in alphabetical order: the file must keep its order.
    std::ofstream(config_) << R"({
  "sim": {
    "world": ")" + world_.string() +
                                  R"(",
    "seed": 3,
    "camera": {"mount": {"x": 0.25, "z": 1.1234, "pitch_deg": 21.5, "roll_deg": -1.5, "yaw_deg": 2.0},
               "render_rgb": false}
  },
  "log": {"level": "warning"},
  "runtime": {"control_hz": 10}
}
)";
  }
  void TearDown() override { fs::remove_all(root_); }

  int Run(std::vector<std::string> args) {
    args.insert(args.begin(), "calibrate-camera");
    out_.str("");
    err_.str("");
    return CalibrateCameraCommand(args, out_, err_);
  }

  fs::path root_, world_, config_;
  std::ostringstream out_, err_;
};

TEST_F(CalibrateCameraTest, WriteStoresTheMeasuredMountAndKeepsTheRest) {
  ASSERT_EQ(Run({"--config", config_.string(), "--frames", "3", "--write"}), 0) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("height"));
  EXPECT_THAT(out_.str(), HasSubstr("+/-"));
  EXPECT_THAT(out_.str(), HasSubstr("wrote sim.camera.mount"));
  // The file is a valid config with the measured mount (the simulated camera's true one).
  auto config = LoadConfigFile(config_.string());
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const nav::CameraMount& m = config->sim.camera.mount;
  EXPECT_NEAR(m.z, 1.1234, 0.01);
  EXPECT_NEAR(m.pitch_deg, 21.5, 0.5);
  EXPECT_NEAR(m.roll_deg, -1.5, 0.5);
  EXPECT_NEAR(m.yaw_deg, 2.0, 1.0);
  EXPECT_DOUBLE_EQ(m.x, 0.25);
  // Every other key as it was, in the file's order.
  EXPECT_EQ(config->sim.seed, 3);
  EXPECT_EQ(config->log.level, "warning");
  EXPECT_FALSE(config->sim.camera.render_rgb);
  const std::string text = ReadFile(config_);
  EXPECT_LT(text.find("\"sim\""), text.find("\"log\""));
  EXPECT_LT(text.find("\"log\""), text.find("\"runtime\""));
  EXPECT_LT(text.find("\"pitch_deg\""), text.find("\"roll_deg\""));
  EXPECT_EQ(text.find("\"intrinsics\""), std::string::npos) << "defaults must not be added";
  // Rounded as printed: 0.1 mm and 0.001 degrees, the shortest decimal.
  const auto written = nlohmann::json::parse(text)["sim"]["camera"]["mount"];
  EXPECT_DOUBLE_EQ(written["z"].get<double>() * 1e4, std::round(m.z * 1e4));
  EXPECT_THAT(written["z"].dump().size(), ::testing::Le(6u)) << written["z"].dump();
  char pitch[32];
  std::snprintf(pitch, sizeof pitch, "%.3f deg", written["pitch_deg"].get<double>());
  EXPECT_THAT(out_.str(), HasSubstr(pitch)) << "the printout shows what is written";
  // No temporary file is left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root_)) ++files;
  EXPECT_EQ(files, 2);
}

TEST_F(CalibrateCameraTest, WithoutWriteTheConfigIsUntouched) {
  const std::string before = ReadFile(config_);
  ASSERT_EQ(Run({"--config", config_.string(), "--frames", "2"}), 0) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("not written"));
  EXPECT_THAT(out_.str(), HasSubstr("yaw"));
  EXPECT_EQ(ReadFile(config_), before);
}

TEST_F(CalibrateCameraTest, WriteCameraMountReplacesOnlyTheMountsAngles) {
  nav::CameraMount mount;
  mount.x = 9.0;  // not written: the calibration does not measure x and y
  mount.z = 0.95;
  mount.pitch_deg = 17.25;
  mount.roll_deg = 1.5;
  mount.yaw_deg = -30.0;
  ASSERT_TRUE(WriteCameraMount(config_.string(), mount, /*with_yaw=*/false).ok());
  auto config = LoadConfigFile(config_.string());
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_DOUBLE_EQ(config->sim.camera.mount.z, 0.95);
  EXPECT_DOUBLE_EQ(config->sim.camera.mount.pitch_deg, 17.25);
  EXPECT_DOUBLE_EQ(config->sim.camera.mount.roll_deg, 1.5);
  EXPECT_DOUBLE_EQ(config->sim.camera.mount.yaw_deg, 2.0);
  EXPECT_DOUBLE_EQ(config->sim.camera.mount.x, 0.25);
  ASSERT_TRUE(WriteCameraMount(config_.string(), mount, /*with_yaw=*/true).ok());
  EXPECT_DOUBLE_EQ(LoadConfigFile(config_.string())->sim.camera.mount.yaw_deg, -30.0);

  // A config without a sim section gets one, with only the mount.
  const fs::path bare = root_ / "bare.json";
  std::ofstream(bare) << R"({"log": {"level": "error"}})";
  ASSERT_TRUE(WriteCameraMount(bare.string(), mount, false).ok());
  const auto json = nlohmann::json::parse(ReadFile(bare));
  EXPECT_EQ(json["log"]["level"], "error");
  EXPECT_EQ(json["sim"]["camera"]["mount"].size(), 3u);
}

TEST_F(CalibrateCameraTest, AMountTheConfigWouldRefuseIsNotWritten) {
  const std::string before = ReadFile(config_);
  nav::CameraMount mount;
  mount.z = 5.0;  // outside sim.camera.mount.z's [0.1, 3]
  const nav::Status s = WriteCameraMount(config_.string(), mount, false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), "invalid_config");
  EXPECT_THAT(s.message(), HasSubstr("would not be valid"));
  EXPECT_THAT(s.message(), HasSubstr("sim.camera.mount.z"));
  EXPECT_EQ(ReadFile(config_), before);
}

TEST_F(CalibrateCameraTest, WriteNeedsAConfigFile) {
  EXPECT_EQ(Run({"--write"}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("--write needs --config FILE"));
  EXPECT_TRUE(out_.str().empty()) << "refused before taking frames";
}

TEST_F(CalibrateCameraTest, BadPathsGiveClearErrors) {
  const std::string missing = (root_ / "missing.json").string();
  EXPECT_EQ(Run({"--config", missing, "--write"}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("cannot read config '" + missing + "'"));
  const nav::Status s = WriteCameraMount(missing, nav::CameraMount{}, false);
  EXPECT_THAT(s.message(), HasSubstr("cannot read config '" + missing + "'"));
  // The config's folder gone between reading and writing: nothing to rename into.
  const fs::path gone = root_ / "gone" / "chair.json";
  EXPECT_FALSE(WriteCameraMount(gone.string(), nav::CameraMount{}, false).ok());

  EXPECT_EQ(Run({"--world", (root_ / "no-world.json").string(), "--frames", "1"}), 1);
  EXPECT_THAT(err_.str(), HasSubstr("no-world.json"));
  EXPECT_EQ(Run({"--options", (root_ / "no-options.json").string()}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("cannot read calibration options"));
}

TEST_F(CalibrateCameraTest, BadArgumentsAndOptionsAreRefused) {
  EXPECT_EQ(Run({"--frames", "0"}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("--frames must be between 1 and 1000"));
  EXPECT_EQ(Run({"--no-such-flag"}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("no-such-flag"));
  const fs::path options = root_ / "options.json";
  std::ofstream(options) << R"({"max_range": 3.5, "ransac_distanse": 0.02})";
  EXPECT_EQ(Run({"--options", options.string()}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("ransac_distanse: unknown key"));

  auto parsed = ParseMountCalibrationOptions(R"({"max_range": 3.5, "seed": 9})", "o.json");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_DOUBLE_EQ(parsed->max_range, 3.5);
  EXPECT_EQ(parsed->seed, 9);
  EXPECT_EQ(parsed->decimation, 2);  // default kept
  parsed = ParseMountCalibrationOptions(R"({"decimation": 3})", "o.json");
  EXPECT_THAT(parsed.status().message(), HasSubstr("o.json: decimation: 3 is not one of"));
  parsed = ParseMountCalibrationOptions(R"({"min_range": 3, "max_range": 2})", "o.json");
  EXPECT_THAT(parsed.status().message(), HasSubstr("min_range >= max_range"));
}

TEST_F(CalibrateCameraTest, AViewWithoutFloorFailsWithTheReason) {
  // Camera looking up: nothing in range.
  const fs::path up = root_ / "up.json";
  std::ofstream(up) << R"({"sim": {"world": ")" + world_.string() +
                           R"(", "camera": {"mount": {"pitch_deg": -30}}}})";
  EXPECT_EQ(Run({"--config", up.string(), "--frames", "2"}), 1);
  EXPECT_THAT(err_.str(), HasSubstr("too_few_floor_points"));
}

}  // namespace
}  // namespace autochair::server
