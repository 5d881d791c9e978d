// The stand-in of a build without OpenNI2 (openni2_unavailable.cc), tested in every build.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hw/openni2/openni2_camera.h"

namespace autochair::hw::openni2 {
namespace {

using ::testing::HasSubstr;

TEST(OpenNi2UnavailableTest, CameraOpenni2IsAClearError) {
  EXPECT_FALSE(OpenNi2Available());
  auto camera = OpenOpenNi2Camera(OpenNi2CameraOptions{});
  ASSERT_FALSE(camera.ok());
  EXPECT_EQ(camera.status().code(), "camera_unavailable");
  EXPECT_THAT(camera.status().message(), HasSubstr("built without OpenNI2"));
  EXPECT_THAT(camera.status().message(), HasSubstr("libopenni2-dev"));
}

TEST(OpenNi2UnavailableTest, BadOptionsAreRefusedFirst) {
  OpenNi2CameraOptions bad;
  bad.min_range = 5;
  auto camera = OpenOpenNi2Camera(bad);
  ASSERT_FALSE(camera.ok());
  EXPECT_EQ(camera.status().code(), "invalid_config");
}

}  // namespace
}  // namespace autochair::hw::openni2
