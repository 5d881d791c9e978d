#include "nav/slam/local_slam.h"

#include <gtest/gtest.h>

#include <numbers>

#include "nav/core/angle.h"
#include "nav/slam/odometry_noise.h"
#include "nav/slam/trajectory_error.h"
#include "tests/nav/slam/synthetic_scans.h"

namespace autochair::nav::slam {
namespace {

using testing::CorridorTour;
using testing::SimulateScan;
using testing::SquareCorridor;

struct LapRun {
  std::vector<Pose2> truth, odometry, estimate;
  LocalSlamStats stats;
  std::size_t submaps = 0;
};

// One lap of the square corridor with the odometry noise and 1 cm range noise.
LapRun CorridorLap(std::uint64_t seed, const LocalSlamOptions& options = {}) {
  LapRun run;
  const testing::SegmentWorld world = SquareCorridor(12, 2);
  run.truth = CorridorTour(12, 2, 0.3, 1);
  run.odometry = MakeNoisyOdometry(run.truth, {}, seed);
  NormalRng range_noise(seed + 1000);
  LocalSlam slam(options);
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const RangeScan scan =
        SimulateScan(world, run.truth[i], 180, std::numbers::pi, 20.0, 0.01, &range_noise);
    slam.AddScan(scan, run.odometry[i]);
  }
  run.estimate = slam.trajectory();
  run.stats = slam.stats();
  run.submaps = slam.submaps().size();
  return run;
}

// Weighting each point by the simulated sensor's true noise (1 cm): the scans are exact, so
// the estimate should follow them closely.
TEST(LocalSlamTest, BeatsRawOdometryAroundASquareCorridor) {
  LocalSlamOptions options;
  options.icp.point_sigma_m = 0.01;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const LapRun run = CorridorLap(seed, options);
    ASSERT_EQ(run.estimate.size(), run.truth.size());
    const RelativeError odom = RelativePoseError(run.odometry, run.truth);
    const RelativeError slam = RelativePoseError(run.estimate, run.truth);
    const double odom_ate = AteRmse(run.odometry, run.truth);
    const double slam_ate = AteRmse(run.estimate, run.truth);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_LT(slam.trans_mean_m, 0.5 * odom.trans_mean_m);
    EXPECT_LT(slam.rot_mean_deg, 0.5 * odom.rot_mean_deg);
    EXPECT_LT(slam.trans_mean_m, 0.01);
    EXPECT_LT(slam_ate, 0.5 * odom_ate);
    EXPECT_EQ(run.stats.matched, static_cast<int>(run.truth.size()) - 1);
  }
}

// The defaults weight points for real logs (point_sigma_m 0.1) and still beat odometry here.
TEST(LocalSlamTest, DefaultsBeatRawOdometryAroundASquareCorridor) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const LapRun run = CorridorLap(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const RelativeError odom = RelativePoseError(run.odometry, run.truth);
    const RelativeError slam = RelativePoseError(run.estimate, run.truth);
    EXPECT_LT(slam.trans_mean_m, 0.8 * odom.trans_mean_m);
    EXPECT_LT(slam.rot_mean_deg, 0.8 * odom.rot_mean_deg);
    EXPECT_LT(AteRmse(run.estimate, run.truth), 0.5 * AteRmse(run.odometry, run.truth));
  }
}

TEST(LocalSlamTest, RotatesSubmapsEveryHalfSubmap) {
  LocalSlamOptions options;
  options.submap.scans_per_submap = 20;
  const LapRun run = CorridorLap(1, options);
  const std::size_t scans = run.truth.size();
  // A new submap every 10 scans.
  EXPECT_EQ(run.submaps, (scans + 9) / 10);
}

TEST(LocalSlamTest, FinishedSubmapsHoldTheirScanCount) {
  LocalSlamOptions options;
  options.submap.scans_per_submap = 10;
  LocalSlam slam(options);
  const testing::SegmentWorld world = testing::AnalyticRoom();
  for (int i = 0; i < 23; ++i) {
    slam.AddScan(SimulateScan(world, Pose2(2 + 0.1 * i, 3, 0)), Pose2(2 + 0.1 * i, 3, 0));
  }
  ASSERT_EQ(slam.submaps().size(), 5u);  // started at scans 0, 5, 10, 15, 20
  EXPECT_TRUE(slam.submaps()[0].finished && slam.submaps()[1].finished &&
              slam.submaps()[2].finished);
  EXPECT_EQ(slam.submaps()[0].scans, 10);
  EXPECT_FALSE(slam.submaps()[3].finished);
  EXPECT_EQ(slam.submaps()[3].scans, 8);
  EXPECT_EQ(slam.submaps()[4].scans, 3);
}

TEST(LocalSlamTest, TheFirstScanSitsAtItsOdometryAndBlindScansFollowOdometry) {
  LocalSlam slam({});
  const Pose2 start(1, 2, 0.5);
  EXPECT_EQ(slam.AddScan(SimulateScan(testing::AnalyticRoom(), Pose2(4, 3, 0)), start).map_T_base,
            start);
  RangeScan blind;  // no returns at all
  blind.angle_increment = 0.01;
  blind.ranges.assign(100, 0.0f);
  const Pose2 next = start * Pose2(0.4, 0.1, 0.2);
  const LocalSlamResult r = slam.AddScan(blind, next);
  EXPECT_FALSE(r.matched);
  EXPECT_TRUE(IsNear(r.map_T_base, next, 1e-9, 1e-9));
  EXPECT_EQ(slam.stats().too_few_points, 1);
}

TEST(LocalSlamTest, TheSearchWindowGrowsWithTheStep) {
  LocalSlam slam({});
  const SearchWindow still = slam.WindowFor(Pose2());
  const SearchWindow metre = slam.WindowFor(Pose2(1.0, 0, 0));
  const SearchWindow turn = slam.WindowFor(Pose2(0.5, 0, 1.5));
  EXPECT_NEAR(still.linear_m, 0.1, 1e-12);  // the minimum
  EXPECT_NEAR(RadToDeg(still.angular_rad), 2.0, 1e-9);
  // 1 m: sigma_r = 1 + 0.3 deg, 4 sigma = 5.2 deg; sigma_t = 2 cm + 1.1 cm, 4 sigma = 12.5 cm.
  EXPECT_NEAR(RadToDeg(metre.angular_rad), 5.2, 1e-9);
  EXPECT_NEAR(metre.linear_m, 4 * (0.02 + 0.5 * DegToRad(1.3)), 1e-9);
  EXPECT_GT(turn.angular_rad, metre.angular_rad);
}

TEST(LocalSlamOptionsTest, RejectsBadCombinations) {
  EXPECT_TRUE(LocalSlamOptions{}.Validate().ok());
  LocalSlamOptions o;
  o.min_range_m = 5;
  o.max_range_m = 4;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.min_linear_window_m = 0.6;
  EXPECT_NE(o.Validate().message().find("min_linear_window_m"), std::string::npos);
  o = {};
  o.submap.hit_probability = 0.3;
  EXPECT_NE(o.Validate().message().find("submap.hit_probability"), std::string::npos);
  o = {};
  o.refinement.occupied_weight = 0;
  EXPECT_NE(o.Validate().message().find("refinement.occupied_weight"), std::string::npos);
}

}  // namespace
}  // namespace autochair::nav::slam
