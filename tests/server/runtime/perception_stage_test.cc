#include "server/runtime/stages/perception_stage.h"

#include <gtest/gtest.h>

#include <memory>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/scene.h"
#include "nav/core/time.h"

namespace autochair::server {
namespace {

// A frame of the office from its first start, rendered by a camera with intrinsics `k`.
std::shared_ptr<const nav::RgbdFrame> OfficeFrame(const nav::CameraIntrinsics& k, nav::Time stamp) {
  auto world = hw::sim::LoadBundledWorld("office");
  EXPECT_TRUE(world.ok());
  const hw::sim::Scene scene = hw::sim::BuildScene(*world);
  hw::sim::DepthCameraOptions options;
  options.intrinsics = k;
  options.render_rgb = false;
  const hw::sim::DepthCamera camera(scene, options);
  auto frame = camera.Render(world->starts.front().pose, {}, stamp, 1, 0).frame;
  return std::make_shared<const nav::RgbdFrame>(std::move(frame));
}

// A VGA camera with the field of view of an Asus Xtion (58 x 45 degrees).
nav::CameraIntrinsics Vga() {
  nav::CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 570.3;
  k.cx = 319.5;
  k.cy = 239.5;
  k.min_range = 0.5;
  k.max_range = 4.5;
  return k;
}

TEST(PerceptionStageTest, FramesOfAnotherCameraModelAreProcessedWithTheirOwnCalibration) {
  const nav::CameraIntrinsics configured = hw::sim::DepthCameraOptions{}.intrinsics;
  ASSERT_NE(configured.width, Vga().width);
  PerceptionStage stage({}, {}, configured, hw::sim::DepthCameraOptions{}.mount);
  RuntimeState state;
  const nav::Time t = nav::TimeFromSeconds(1.0);
  state.frame = OfficeFrame(Vga(), t);
  TickContext tick;
  tick.now = t;
  stage.Step(tick, state);
  EXPECT_TRUE(state.perception_status.ok()) << state.perception_status.ToString();
  ASSERT_TRUE(state.perception);
  EXPECT_EQ(state.perception->stamp, t);
  EXPECT_FALSE(state.perception->obstacle_cells.empty());

  // And back: a frame of the configured model is processed too.
  state.frame = OfficeFrame(configured, t + std::chrono::milliseconds(100));
  tick.now = state.frame->stamp;
  stage.Step(tick, state);
  EXPECT_TRUE(state.perception_status.ok()) << state.perception_status.ToString();
  EXPECT_EQ(state.perception->stamp, state.frame->stamp);
}

TEST(PerceptionStageTest, AFrameWithUnusableIntrinsicsIsRefusedWithTheReason) {
  const nav::CameraIntrinsics configured = hw::sim::DepthCameraOptions{}.intrinsics;
  PerceptionStage stage({}, {}, configured, hw::sim::DepthCameraOptions{}.mount);
  RuntimeState state;
  const nav::Time t = nav::TimeFromSeconds(1.0);
  auto frame = std::make_shared<nav::RgbdFrame>(*OfficeFrame(configured, t));
  frame->intrinsics.fx = -1.0;  // garbage from a device
  state.frame = frame;
  TickContext tick;
  tick.now = t;
  stage.Step(tick, state);
  EXPECT_FALSE(state.perception_status.ok());
  EXPECT_EQ(state.perception_status.code(), "intrinsics_mismatch");
  EXPECT_FALSE(state.perception);
}

}  // namespace
}  // namespace autochair::server
