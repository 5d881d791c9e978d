// The front end on the first 300 scans of the real Intel Research Lab log (shared data; skipped
// when absent), with the synthetic odometry.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "nav/slam/local_slam.h"
#include "nav/slam/odometry_noise.h"
#include "nav/slam/trajectory_error.h"
#include "tests/nav/slam/carmen_file.h"

namespace autochair::nav::slam {
namespace {

const std::string kIntel =
    std::string(AUTOCHAIR_SHARED_DATA_DIR) + "/carmen/intel-corrected.log.gz";

TEST(LocalSlamDataTest, IntelSliceRelativeErrorIsBounded) {
  if (!std::filesystem::exists(kIntel)) GTEST_SKIP() << "no shared data at " << kIntel;
  auto log = testing::LoadCarmenLogFile(kIntel);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_GE(log->scans.size(), 300u);
  std::vector<Pose2> truth;
  for (std::size_t i = 0; i < 300; ++i) truth.push_back(log->scans[i].pose);
  const std::vector<Pose2> odometry = MakeNoisyOdometry(truth, {}, 1);
  LocalSlam slam({});
  for (std::size_t i = 0; i < truth.size(); ++i) slam.AddScan(log->scans[i].scan, odometry[i]);
  const RelativeError odom = RelativePoseError(odometry, truth);
  const RelativeError rpe = RelativePoseError(slam.trajectory(), truth);
  std::printf("intel[0:300] rpe %.4f m %.3f deg, odometry %.4f m %.3f deg\n", rpe.trans_mean_m,
              rpe.rot_mean_deg, odom.trans_mean_m, odom.rot_mean_deg);
  EXPECT_LT(rpe.trans_mean_m, 0.025);  // 0.017 when written (odometry: 0.033)
  EXPECT_LT(rpe.trans_mean_m, 0.7 * odom.trans_mean_m);
  EXPECT_LT(rpe.rot_mean_deg, 0.5 * odom.rot_mean_deg);
}

}  // namespace
}  // namespace autochair::nav::slam
