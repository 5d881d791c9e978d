#include "nav/slam/trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::slam {
namespace {

std::vector<Pose2> Wiggle(int n) {
  std::vector<Pose2> out;
  for (int i = 0; i < n; ++i) out.emplace_back(0.25 * i, std::sin(0.3 * i), 0.2 * std::cos(i));
  return out;
}

TEST(TrajectoryErrorTest, ARigidlyMovedCopyHasNoError) {
  const auto truth = Wiggle(50);
  const Pose2 moved(3.0, -2.0, 1.1);
  std::vector<Pose2> estimate;
  for (const Pose2& p : truth) estimate.push_back(moved * p);
  const Pose2 align = AlignRigid2D(estimate, truth);
  EXPECT_TRUE(IsNear(align, moved.inverse(), 1e-9, 1e-9)) << align;
  EXPECT_NEAR(AteRmse(estimate, truth), 0.0, 1e-9);
  const RelativeError rpe = RelativePoseError(estimate, truth, 1.0);
  EXPECT_GT(rpe.pairs, 30);
  EXPECT_NEAR(rpe.trans_mean_m, 0.0, 1e-9);
  EXPECT_NEAR(rpe.rot_mean_deg, 0.0, 1e-9);
}

TEST(TrajectoryErrorTest, AConstantOffsetIsTheAte) {
  // Shifting half of the poses by +d and half by -d along y: no rigid motion helps.
  const auto truth = Wiggle(40);
  std::vector<Pose2> estimate;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double d = i % 2 ? 0.1 : -0.1;
    estimate.emplace_back(truth[i].x(), truth[i].y() + d, truth[i].yaw());
  }
  EXPECT_NEAR(AteRmse(estimate, truth), 0.1, 0.01);
}

TEST(TrajectoryErrorTest, RelativeErrorOfAStretchedTrajectory) {
  // Straight line, 0.25 m steps; the estimate says 0.26 m: pairs 1 m apart (4 steps) are 4 cm off.
  std::vector<Pose2> truth, estimate;
  for (int i = 0; i < 20; ++i) {
    truth.emplace_back(0.25 * i, 0, 0);
    estimate.emplace_back(0.26 * i, 0, 0);
  }
  const RelativeError rpe = RelativePoseError(estimate, truth, 1.0);
  EXPECT_EQ(rpe.pairs, 16);
  EXPECT_NEAR(rpe.trans_mean_m, 0.04, 1e-9);
  EXPECT_NEAR(rpe.rot_mean_deg, 0.0, 1e-9);
}

TEST(TrajectoryErrorTest, RelativeRotationError) {
  std::vector<Pose2> truth, estimate;
  for (int i = 0; i < 10; ++i) {
    truth.emplace_back(0.5 * i, 0, 0);
    estimate.emplace_back(0.5 * i, 0, DegToRad(1.0) * i);  // one degree more per step
  }
  const RelativeError rpe = RelativePoseError(estimate, truth, 1.0);
  EXPECT_NEAR(rpe.rot_mean_deg, 2.0, 1e-9);  // pairs two steps apart
}

}  // namespace
}  // namespace autochair::nav::slam
