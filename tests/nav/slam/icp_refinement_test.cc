#include "nav/slam/icp_refinement.h"

#include <gtest/gtest.h>

#include "nav/core/angle.h"
#include "nav/slam/correlative_search.h"
#include "nav/slam/pose_refinement.h"
#include "tests/nav/slam/room_fixture.h"

namespace autochair::nav::slam {
namespace {

using testing::AnalyticRoom;
using testing::RoomSubmap;
using testing::SimulateScan;

TEST(IcpRefinementTest, RecoversAKnownOffsetToAMillimetre) {
  const Submap room = RoomSubmap();
  for (const Pose2& truth : {Pose2(3.3, 2.2, 0.4), Pose2(5.1, 3.7, -1.2), Pose2(1.6, 4.4, 2.9)}) {
    const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
    const Pose2 guess = truth * Pose2(0.03, -0.025, DegToRad(0.5));
    PosePrior loose{guess, 10.0, 10.0};  // practically no prior
    const IcpResult r = RefineIcp(room.returns, points, guess, loose, {});
    EXPECT_TRUE(IsNear(r.pose, truth, 0.002, DegToRad(0.05))) << r.pose << " vs " << truth;
    EXPECT_GT(r.pairs, 150);
  }
}

TEST(IcpRefinementTest, TheWholeMatcherRecoversALargeOffset) {
  // The front end's chain: correlative search, bilinear refinement, ICP.
  const Submap room = RoomSubmap();
  const Pose2 truth(4.2, 2.6, -0.7);
  const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
  const Pose2 prediction = truth * Pose2(-0.15, 0.11, DegToRad(-5));
  SearchWindow window;
  window.linear_m = 0.25;
  window.angular_rad = DegToRad(8);
  const CorrelativeMatch coarse = CorrelativeSearch(room.grid, points, prediction, window);
  const RefinedPose grid_fit = RefinePose(room.grid, points, coarse.pose, prediction, {});
  const IcpResult fine = RefineIcp(room.returns, points, grid_fit.pose, {prediction, 1.0, 1.0}, {});
  EXPECT_TRUE(IsNear(fine.pose, truth, 0.003, DegToRad(0.05))) << fine.pose;
}

TEST(IcpRefinementTest, AFirmPriorWins) {
  const Submap room = RoomSubmap();
  const Pose2 truth(3.3, 2.2, 0.4);
  const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
  const Pose2 prior = truth * Pose2(0.03, 0.0, 0.0);
  const IcpResult r = RefineIcp(room.returns, points, prior, {prior, 1e-5, 1e-6}, {});
  EXPECT_TRUE(IsNear(r.pose, prior, 1e-4, 1e-5)) << r.pose;
}

TEST(IcpRefinementTest, TooFewPairsLeaveThePose) {
  const Submap room = RoomSubmap();
  const Pose2 far(60, 60, 0);
  const IcpResult r = RefineIcp(room.returns, {{1, 0}, {2, 0}}, far, {far, 1, 1}, {});
  EXPECT_EQ(r.pose, far);
  EXPECT_EQ(r.pairs, 0);
  EXPECT_EQ(r.iterations, 0);
}

TEST(HitMomentsTest, FitsTheLocalWall) {
  HitMoments m(0.05);
  // Returns along the line y = 0.013 (inside one row of cells), x from 0.9 to 1.1.
  for (int i = 0; i <= 20; ++i) m.Add({0.9 + 0.01 * i, 0.013});
  HitMoments::Surface s;
  ASSERT_TRUE(m.SurfaceAt({1.0, 0.04}, 3, s));
  EXPECT_NEAR(s.mean.y(), 0.013, 1e-9);
  EXPECT_NEAR(std::abs(s.normal.y()), 1.0, 1e-9);
  EXPECT_FALSE(m.SurfaceAt({1.0, 0.5}, 3, s));  // nothing around
  // A blob (a post seen as a cluster) has no normal: point-to-point.
  HitMoments blob(0.05);
  for (double dx : {-0.01, 0.0, 0.01}) {
    for (double dy : {-0.01, 0.0, 0.01}) blob.Add({2.0 + dx, 3.0 + dy});
  }
  ASSERT_TRUE(blob.SurfaceAt({2.0, 3.0}, 3, s));
  EXPECT_TRUE(s.normal.isZero());
  EXPECT_NEAR((s.mean - Eigen::Vector2d(2.0, 3.0)).norm(), 0.0, 1e-9);
}

TEST(IcpOptionsTest, Validates) {
  EXPECT_TRUE(IcpOptions{}.Validate().ok());
  IcpOptions bad;
  bad.point_sigma_m = 0;
  EXPECT_NE(bad.Validate().message().find("point_sigma_m"), std::string::npos);
}

}  // namespace
}  // namespace autochair::nav::slam
