#include "hw/openni2/openni2_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/config/options_json.h"

namespace autochair::hw::openni2 {
namespace {

using ::testing::HasSubstr;

// The config's reader (server/config/options_json.h) parses the section through VisitFields.
nav::Status Parse(const std::string& text, OpenNi2CameraOptions& options) {
  return server::JsonOptionsReader(nlohmann::json::parse(text), "test.json", "devices.openni2")
      .Read(options);
}

TEST(OpenNi2CameraOptionsTest, DefaultsAreAVgaCameraAt30Hz) {
  OpenNi2CameraOptions o;
  EXPECT_EQ(o.uri, "");
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 480);
  EXPECT_EQ(o.fps, 30);
  EXPECT_FALSE(o.mirror);
  EXPECT_TRUE(o.registration);
  EXPECT_TRUE(o.Validate().ok());
}

TEST(OpenNi2CameraOptionsTest, ParsesEveryKey) {
  OpenNi2CameraOptions o;
  ASSERT_TRUE(Parse(R"({"uri": "1d27/0601@2/5", "width": 320, "height": 240, "fps": 60,
                        "mirror": true, "registration": false, "reconnect_s": 5,
                        "frame_timeout_s": 0.5, "min_range": 0.6, "max_range": 3.5})",
                    o)
                  .ok());
  EXPECT_EQ(o.uri, "1d27/0601@2/5");
  EXPECT_EQ(o.width, 320);
  EXPECT_EQ(o.height, 240);
  EXPECT_EQ(o.fps, 60);
  EXPECT_TRUE(o.mirror);
  EXPECT_FALSE(o.registration);
  EXPECT_DOUBLE_EQ(o.reconnect_s, 5.0);
  EXPECT_DOUBLE_EQ(o.frame_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(o.min_range, 0.6);
  EXPECT_DOUBLE_EQ(o.max_range, 3.5);
}

TEST(OpenNi2CameraOptionsTest, RejectsUnknownKeysBadValuesAndBadCombinations) {
  OpenNi2CameraOptions o;
  nav::Status s = Parse(R"({"resolution": "vga"})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("devices.openni2.resolution: unknown key"));
  EXPECT_THAT(s.message(), HasSubstr("frame_timeout_s"));  // the known keys are listed

  s = Parse(R"({"fps": 500})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("devices.openni2.fps: 500 is outside"));

  s = Parse(R"({"width": "640"})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("expected an integer"));

  s = Parse(R"({"fps": 5, "frame_timeout_s": 0.2})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("frame_timeout_s must be at least two frame periods"));

  s = Parse(R"({"min_range": 3, "max_range": 2})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("min_range must be below max_range"));
}

}  // namespace
}  // namespace autochair::hw::openni2
