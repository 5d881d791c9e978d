// The pipeline on frames of the simulated Kinect v2 (noise, flying pixels, metal, glass and
// black surfaces) in the bundled worlds, scored against the camera's per-pixel truth.
#include <gtest/gtest.h>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/scene.h"
#include "nav/perception/perception_pipeline.h"
#include "tests/nav/perception/sim_truth.h"

namespace autochair::nav::perception {
namespace {

// Frames from every start and goal of a world, looking around in four directions.
testing::SimScore ScoreWorld(const std::string& name) {
  auto world = hw::sim::LoadBundledWorld(name);
  EXPECT_TRUE(world.ok()) << world.status().ToString();
  const hw::sim::DepthCameraOptions camera_options;
  const hw::sim::DepthCamera camera(hw::sim::BuildScene(*world), camera_options);
  const PerceptionOptions options;
  const PerceptionPipeline pipeline(options, camera_options.intrinsics, camera_options.mount);
  std::vector<Pose2> poses;
  for (const auto& s : world->starts) poses.push_back(s.pose);
  for (const auto& g : world->goals) poses.push_back(g.pose);
  testing::SimScore score;
  std::uint64_t sequence = 0;
  for (const Pose2& p : poses) {
    for (int k = 0; k < 4; ++k) {
      const Pose2 pose = p * Pose2(0, 0, k * 1.5708);
      const Time stamp = TimeFromSeconds(0.1 * static_cast<double>(sequence));
      const auto frame = camera.Render(pose, hw::sim::PeopleAt(*world, 0.1 * sequence), stamp,
                                       /*seed=*/7, sequence);
      ++sequence;
      auto result = pipeline.Process(frame.frame, stamp);
      if (!result.ok()) {
        // Facing a wall closer than the camera's range: the view is unknown, said so.
        EXPECT_EQ(result.status().code(), "no_valid_depth") << name << " " << pose;
        continue;
      }
      score.Add(*result,
                testing::SimTruthCells(frame, camera_options.mount, options, options.max_range),
                options.cell_size);
    }
  }
  return score;
}

TEST(SimFramesTest, OfficeObstaclesAreFoundWithoutPhantoms) {
  const auto s = ScoreWorld("office");
  EXPECT_GT(s.recall_n, 1000);
  EXPECT_GE(s.obstacle_recall(), 0.95);
  EXPECT_GE(s.obstacle_precision(), 0.95);
  EXPECT_LE(s.ground_false_obstacle_rate(), 0.01);
}

TEST(SimFramesTest, ApartmentStepDownIsSeen) {
  const auto s = ScoreWorld("apartment");
  EXPECT_GT(s.drop_n, 100) << "the sunken living room must be in view from some goal";
  EXPECT_GE(s.dropoff_recall(), 0.9);
  EXPECT_GE(s.obstacle_recall(), 0.95);
  EXPECT_GE(s.obstacle_precision(), 0.95);
  EXPECT_LE(s.ground_false_obstacle_rate(), 0.01);
}

}  // namespace
}  // namespace autochair::nav::perception
