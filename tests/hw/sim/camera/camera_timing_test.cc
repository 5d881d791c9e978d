#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "hw/sim/camera/depth_camera.h"
#include "tests/hw/sim/camera/camera_test_scenes.h"

namespace autochair::hw::sim {
namespace {

// Prints the full-frame render time on the office scene (512 x 424, noise, flying pixels,
// material effects and colour). It only prints: a shared, noisy machine must not fail a test
// on time. The budget is 10 ms median on one core in a Release build. Timed for each
// renderer, which give the same bytes.
class CameraTimingTest : public ::testing::TestWithParam<const char*> {};

TEST_P(CameraTimingTest, PrintsFullFrameTimeOnAnOfficeFloor) {
  const Scene scene = testing::OfficeScene();
  DepthCameraOptions options;
  options.renderer = GetParam();
  const DepthCamera camera(scene, options);
  const std::vector<SolidCylinder> people{
      testing::CylinderSolid({6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson),
      testing::CylinderSolid({12.0, 6.8}, 0.25, 0, 1.75, 901, Material::kFabric,
                             HitClass::kPerson)};
  // A drive down the corridor, turning to look into the rooms and along the corridor.
  constexpr int kFrames = 60;
  std::vector<double> ms;
  std::size_t valid = 0;
  for (int i = 0; i < kFrames; ++i) {
    const nav::Pose2 pose(1.0 + 0.28 * i, 7.0, 0.6 * std::sin(0.35 * i) + (i % 20 < 10 ? 0 : 3));
    const auto start = std::chrono::steady_clock::now();
    const SimCameraFrame f = camera.Render(pose, people, nav::TimeFromSeconds(0.1 * i), 1, i);
    const auto end = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
    valid +=
        f.frame.depth_mm.size() - std::count(f.frame.depth_mm.begin(), f.frame.depth_mm.end(), 0);
  }
  std::sort(ms.begin(), ms.end());
  std::printf(
      "[camera timing] office scene: %zu boxes + %zu cylinders, grid %d x %d cells of %.2f m\n"
      "[camera timing] %s: %d frames 512x424 full model: median %.2f ms, min %.2f ms, "
      "p90 %.2f ms; %.0f valid depth pixels per frame\n",
      scene.boxes.size(), scene.cylinders.size(), camera.caster().grid().cells_x(),
      camera.caster().grid().cells_y(), camera.caster().grid().cell_size(), GetParam(), kFrames,
      ms[ms.size() / 2], ms.front(), ms[ms.size() * 9 / 10], static_cast<double>(valid) / kFrames);
  EXPECT_GT(valid, 0u);
}

INSTANTIATE_TEST_SUITE_P(BothRenderers, CameraTimingTest, ::testing::Values("raster", "raycast"));

}  // namespace
}  // namespace autochair::hw::sim
