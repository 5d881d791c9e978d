// Bad input never crashes and never yields a frame that reads as "no obstacles": the pipeline
// returns a typed status instead, so the consumer knows the data is missing.
#include <gtest/gtest.h>

#include <limits>

#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

class BadInput : public ::testing::Test {
 protected:
  BadInput() : pipeline_(OptionsWith(), CameraIntrinsics{}, CameraMount{}) {
    good_ = RenderScene(WallAhead(2.0)).frame;
    now_ = good_.stamp + FromSeconds(0.05);
  }

  void ExpectFailure(const RgbdFrame& frame, const std::string& code) const {
    const Result<PerceptionFrame> result = pipeline_.Process(frame, now_);
    ASSERT_FALSE(result.ok()) << "expected " << code;
    EXPECT_EQ(result.status().code(), code) << result.status().ToString();
    EXPECT_FALSE(result.status().message().empty());
  }

  PerceptionPipeline pipeline_;
  RgbdFrame good_;
  Time now_{};
};

TEST_F(BadInput, GoodFrameIsAccepted) {
  const Result<PerceptionFrame> result = pipeline_.Process(good_, now_);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_FALSE(result->obstacle_cells.empty());
  EXPECT_EQ(result->stamp, good_.stamp);
  EXPECT_EQ(result->scan.stamp, good_.stamp);
}

TEST_F(BadInput, WrongImageSize) {
  RgbdFrame short_depth = good_;
  short_depth.depth_mm.resize(short_depth.depth_mm.size() - 7);
  ExpectFailure(short_depth, "frame_size_mismatch");

  RgbdFrame other_camera = good_;
  other_camera.intrinsics.width = 640;
  other_camera.intrinsics.height = 480;
  other_camera.depth_mm.assign(640 * 480, 2000);
  ExpectFailure(other_camera, "frame_size_mismatch");

  RgbdFrame empty = good_;
  empty.depth_mm.clear();
  ExpectFailure(empty, "frame_size_mismatch");

  RgbdFrame bad_rgb = good_;
  bad_rgb.rgb.assign(5, 0);
  ExpectFailure(bad_rgb, "frame_size_mismatch");
}

TEST_F(BadInput, AllZeroDepth) {
  RgbdFrame zero = good_;
  std::fill(zero.depth_mm.begin(), zero.depth_mm.end(), 0);
  ExpectFailure(zero, "no_valid_depth");
}

TEST_F(BadInput, AllDepthOutOfRange) {
  RgbdFrame saturated = good_;
  std::fill(saturated.depth_mm.begin(), saturated.depth_mm.end(), 65535);
  ExpectFailure(saturated, "no_valid_depth");
  RgbdFrame too_near = good_;
  std::fill(too_near.depth_mm.begin(), too_near.depth_mm.end(), 100);
  ExpectFailure(too_near, "no_valid_depth");
}

TEST_F(BadInput, StaleAndFutureFrames) {
  EXPECT_EQ(pipeline_.Process(good_, good_.stamp + FromSeconds(1.0)).status().code(),
            "stale_frame");
  EXPECT_EQ(pipeline_.Process(good_, good_.stamp - FromSeconds(1.0)).status().code(),
            "stale_frame");
  // Just inside the age limit is fine.
  EXPECT_TRUE(pipeline_.Process(good_, good_.stamp + FromSeconds(0.29)).ok());
}

TEST_F(BadInput, NanIntrinsicsInTheFrame) {
  RgbdFrame frame = good_;
  frame.intrinsics.fx = kNan;
  ExpectFailure(frame, "intrinsics_mismatch");
  frame = good_;
  frame.intrinsics.cy += 3.0;
  ExpectFailure(frame, "intrinsics_mismatch");
}

TEST(BadConfiguration, NonFiniteMount) {
  CameraMount mount;
  mount.pitch_deg = kNan;
  const PerceptionPipeline pipeline(OptionsWith(), CameraIntrinsics{}, mount);
  EXPECT_EQ(pipeline.status().code(), "bad_mount");
  const RgbdFrame frame = RenderScene(WallAhead(2.0)).frame;
  const Result<PerceptionFrame> result = pipeline.Process(frame, frame.stamp);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "bad_mount");

  CameraMount far_away;
  far_away.z = std::numeric_limits<double>::infinity();
  EXPECT_EQ(PerceptionPipeline(OptionsWith(), CameraIntrinsics{}, far_away).status().code(),
            "bad_mount");
}

TEST(BadConfiguration, BadOptionsAndIntrinsics) {
  PerceptionOptions nan_voxel = OptionsWith();
  nan_voxel.voxel_size = kNan;
  EXPECT_EQ(PerceptionPipeline(nan_voxel, {}, {}).status().code(), "invalid_config");
  PerceptionOptions odd_decimation = OptionsWith();
  odd_decimation.decimation = 3;
  EXPECT_EQ(PerceptionPipeline(odd_decimation, {}, {}).status().code(), "invalid_config");
  PerceptionOptions inverted = OptionsWith();
  inverted.min_range = 3.0;
  inverted.max_range = 2.0;
  EXPECT_EQ(PerceptionPipeline(inverted, {}, {}).status().code(), "invalid_config");
  CameraIntrinsics nan_focal;
  nan_focal.fy = kNan;
  const PerceptionPipeline pipeline(OptionsWith(), nan_focal, {});
  EXPECT_EQ(pipeline.status().code(), "invalid_config");
  RgbdFrame frame = RenderScene(FlatFloor()).frame;
  EXPECT_FALSE(pipeline.Process(frame, frame.stamp).ok());
}

TEST(PartialData, MissingHalfOfTheImageIsUnknownNotClear) {
  // The left half of the image returns nothing: its bins must read unknown, never clear.
  RenderedFrame rendered = RenderScene(FlatFloor());
  const CameraIntrinsics k;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width / 2; ++u) rendered.frame.depth_mm[v * k.width + u] = 0;
  }
  const PerceptionPipeline pipeline(OptionsWith(), k, CameraMount{});
  const Result<PerceptionFrame> result = pipeline.Process(rendered.frame, rendered.frame.stamp);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const LaserScan& scan = result->scan;
  int clear_left = 0;
  int clear_right = 0;
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const float angle = scan.angle_min + (b + 0.5f) * scan.angle_increment;
    if (std::isinf(scan.ranges[b])) (angle > 0.05f ? clear_left : clear_right) += 1;
  }
  EXPECT_EQ(clear_left, 0);  // the image's left half looks at +y (the chair's left)
  EXPECT_GT(clear_right, 40);
  for (const Eigen::Vector2f& c : result->ground_cells) EXPECT_LT(c.y(), 0.1f);
}

}  // namespace
}  // namespace autochair::nav::perception::testing
