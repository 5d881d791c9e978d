#include "nav/slam/pose_refinement.h"

#include <gtest/gtest.h>

#include "nav/core/angle.h"
#include "nav/slam/correlative_search.h"
#include "tests/nav/slam/room_fixture.h"

namespace autochair::nav::slam {
namespace {

using testing::AnalyticRoom;
using testing::RoomGrid;
using testing::SimulateScan;

// The grid knows a return only to its 5 cm cell, so the bilinear fit lands within a cell of the
// truth, not closer (the room's walls lie on cell edges, the worst case); ICP on the exact
// returns (icp_refinement_test.cc) does the sub-cell part.
TEST(PoseRefinementTest, RefinesAGuessToWithinACell) {
  const ProbabilityGrid grid = RoomGrid();
  for (const Pose2& truth : {Pose2(3.3, 2.2, 0.4), Pose2(5.1, 3.7, -1.2), Pose2(1.6, 4.4, 2.9)}) {
    const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
    const Pose2 guess = truth * Pose2(0.04, -0.035, DegToRad(1.0));
    PoseRefinementOptions options;
    options.translation_weight = options.rotation_weight = 0;  // no prior: pure fit
    const RefinedPose r = RefinePose(grid, points, guess, guess, options);
    EXPECT_TRUE(IsNear(r.pose, truth, 0.025, DegToRad(0.7))) << r.pose << " vs " << truth;
    EXPECT_GT(r.mean_probability, 0.5);
    EXPECT_GT(r.iterations, 0);
  }
}

TEST(PoseRefinementTest, SearchThenRefineRecoversALargeOffset) {
  const ProbabilityGrid grid = RoomGrid();
  const Pose2 truth(4.2, 2.6, -0.7);
  const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
  const Pose2 prediction = truth * Pose2(-0.15, 0.11, DegToRad(-5));
  SearchWindow window;
  window.linear_m = 0.25;
  window.angular_rad = DegToRad(8);
  const CorrelativeMatch coarse = CorrelativeSearch(grid, points, prediction, window);
  const RefinedPose fine = RefinePose(grid, points, coarse.pose, prediction, {});
  EXPECT_TRUE(IsNear(fine.pose, truth, 0.025, DegToRad(0.7))) << fine.pose;
}

TEST(PoseRefinementTest, ThePriorHoldsAnUnconstrainedPose) {
  // No points inside the grid: only the prior acts, and the pose goes to it.
  const ProbabilityGrid grid = RoomGrid();
  const Pose2 prior(50, 50, 0.2);
  const RefinedPose r = RefinePose(grid, {{1, 0}, {0, 1}}, Pose2(50.03, 49.98, 0.25), prior, {});
  EXPECT_TRUE(IsNear(r.pose, prior, 1e-4, 1e-4)) << r.pose;
}

TEST(PoseRefinementTest, OptionsAreValidated) {
  EXPECT_TRUE(PoseRefinementOptions{}.Validate().ok());
  PoseRefinementOptions bad;
  bad.max_iterations = -1;
  EXPECT_NE(bad.Validate().message().find("max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace autochair::nav::slam
