#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "nav/doors/door_detector.h"
#include "tests/nav/doors/door_cloud_generator.h"

namespace autochair::nav::doors {
namespace {

// Reports the detect time (no assertion: the machine is shared), as a test property and on
// stdout, for a camera-sized cloud and for perception's 5 cm voxel output of it.
double MedianDetectMs(const DoorDetector& detector, const std::vector<Eigen::Vector3f>& points) {
  std::vector<double> ms;
  for (int i = 0; i < 15; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const Result<std::vector<Door>> result = detector.Detect(points);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    EXPECT_TRUE(result.ok()) << result.status().ToString();
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

TEST(DoorTimingTest, ReportsMedianDetectTime) {
  testing::DoorScene scene;
  scene.leaf = testing::DoorScene::Leaf::kLeft;
  scene.extras = testing::Bookshelf(-1.6, -0.8);
  const testing::GeneratedCloud cloud = testing::Generate(scene, testing::View{2.0, 15.0});
  const std::vector<Eigen::Vector3f> voxelled = testing::VoxelCentroids(cloud.points, 0.05);
  const DoorDetector detector;
  const double raw_ms = MedianDetectMs(detector, cloud.points);
  const double voxel_ms = MedianDetectMs(detector, voxelled);
  std::printf("detect median: %.2f ms on %zu points, %.2f ms on %zu voxel centroids\n", raw_ms,
              cloud.points.size(), voxel_ms, voxelled.size());
  RecordProperty("detect_ms_median_raw", std::to_string(raw_ms));
  RecordProperty("detect_ms_median_voxelled", std::to_string(voxel_ms));
}

}  // namespace
}  // namespace autochair::nav::doors
