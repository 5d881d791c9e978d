// Suite `slam` (issue 9): the SLAM front end on a CARMEN log. The log's corrected poses are the
// ground truth; the odometry is either synthetic (the noise model on the true steps,
// seeded) or the log's own odometry fields. `--scan camera` crops each scan to the camera's
// +-35 deg and 4.5 m. The front end runs `--repeat` times on the same input (it is deterministic:
// every run gives the same poses); the speed figures are the median run's wall time, one core.
// There is no loop closure yet, so `loop_closures` is 0 and `ate_rmse_m` is drift, reported
// beside raw odometry's figures (odometry_*) for scale.
#include <chrono>
#include <cstdio>

#include "nav/core/angle.h"
#include "nav/slam/local_slam.h"
#include "nav/slam/odometry_noise.h"
#include "nav/slam/scan_crop.h"
#include "nav/slam/trajectory_error.h"
#include "tests/bench/bench_suite.h"
#include "tests/nav/slam/carmen_file.h"

namespace autochair::bench {
namespace {

using nav::Pose2;
namespace slam = nav::slam;

nav::Result<BenchReport> RunSlamSuite(const BenchContext& ctx) {
  const std::string log_path = ctx.Get("log", "");
  if (log_path.empty()) return nav::Status::Error("bad_option", "--log L is required");
  const std::string scan_mode = ctx.Get("scan", "full");
  if (scan_mode != "full" && scan_mode != "camera") {
    return nav::Status::Error("bad_option", "--scan: '" + scan_mode + "' is not full or camera");
  }
  const std::string odometry_mode = ctx.Get("odometry", "synthetic");
  if (odometry_mode != "synthetic" && odometry_mode != "log") {
    return nav::Status::Error("bad_option",
                              "--odometry: '" + odometry_mode + "' is not synthetic or log");
  }
  auto repeat = ctx.GetNumber("repeat", 3, 1, 1000);
  if (!repeat.ok()) return repeat.status();
  auto log = slam::testing::LoadCarmenLogFile(log_path);
  if (!log.ok()) return log.status();

  std::vector<Pose2> truth, odometry;
  std::vector<slam::RangeScan> scans;
  const slam::ScanCropOptions crop;
  for (const slam::CarmenScan& s : log->scans) {
    truth.push_back(s.pose);
    odometry.push_back(s.odom_pose);
    scans.push_back(scan_mode == "camera" ? slam::CropScan(s.scan, crop) : s.scan);
  }
  if (odometry_mode == "synthetic") odometry = slam::MakeNoisyOdometry(truth, {}, ctx.seed);

  const slam::LocalSlamOptions options;
  std::vector<double> run_ms;
  std::vector<Pose2> estimate;
  slam::LocalSlamStats stats;
  std::size_t submaps = 0;
  std::vector<double> scan_ms;
  for (int run = 0; run < static_cast<int>(*repeat); ++run) {
    slam::LocalSlam front_end(options);
    std::vector<double> per_scan;
    per_scan.reserve(scans.size());
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const auto s0 = std::chrono::steady_clock::now();
      (void)front_end.AddScan(scans[i], odometry[i]);
      per_scan.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count());
    }
    run_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (run == 0) scan_ms = per_scan;
    estimate = front_end.trajectory();
    stats = front_end.stats();
    submaps = front_end.submaps().size();
  }

  const double wall_ms = Median(run_ms);
  const double data_s = log->scans.back().scan.stamp_s - log->scans.front().scan.stamp_s;
  const slam::RelativeError rpe = slam::RelativePoseError(estimate, truth, 1.0);
  const slam::RelativeError odom_rpe = slam::RelativePoseError(odometry, truth, 1.0);
  const double ate = slam::AteRmse(estimate, truth);
  const double odom_ate = slam::AteRmse(odometry, truth);
  double distance = 0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    distance += (truth[i].translation() - truth[i - 1].translation()).norm();
  }

  BenchReport report;
  report.Add("ate_rmse_m", ate);
  report.Add("rpe_trans_mean_m", rpe.trans_mean_m);
  report.Add("rpe_rot_mean_deg", rpe.rot_mean_deg);
  report.Add("realtime_factor", data_s / (wall_ms / 1000.0));
  report.Add("ms_per_scan", wall_ms / static_cast<double>(scans.size()));
  report.Add("loop_closures", 0);  // the front end has no loop closure yet
  report.Add("ms_per_scan_p95", Percentile(scan_ms, 95));
  report.Add("odometry_ate_rmse_m", odom_ate);
  report.Add("odometry_rpe_trans_mean_m", odom_rpe.trans_mean_m);
  report.Add("odometry_rpe_rot_mean_deg", odom_rpe.rot_mean_deg);
  report.Add("scans", static_cast<double>(scans.size()));
  report.Add("matched_fraction",
             scans.size() > 1 ? static_cast<double>(stats.matched) / (scans.size() - 1) : 0.0);
  report.Add("rpe_pairs", rpe.pairs);

  char line[256];
  std::string table;
  std::snprintf(line, sizeof line,
                "log %s: %zu scans, %.1f m, %.0f s of data; scan %s, odometry %s, seed %llu\n",
                log_path.c_str(), scans.size(), distance, data_s, scan_mode.c_str(),
                odometry_mode.c_str(), static_cast<unsigned long long>(ctx.seed));
  table += line;
  std::snprintf(line, sizeof line, "  %-10s %12s %16s %16s\n", "", "ate_rmse_m", "rpe_trans_mean_m",
                "rpe_rot_mean_deg");
  table += line;
  std::snprintf(line, sizeof line, "  %-10s %12.4f %16.4f %16.3f\n", "odometry", odom_ate,
                odom_rpe.trans_mean_m, odom_rpe.rot_mean_deg);
  table += line;
  std::snprintf(line, sizeof line, "  %-10s %12.4f %16.4f %16.3f\n", "slam", ate, rpe.trans_mean_m,
                rpe.rot_mean_deg);
  table += line;
  std::snprintf(line, sizeof line,
                "  %d matched, %d with too few points, %d poor matches; %zu submaps; median of "
                "%d runs",
                stats.matched, stats.too_few_points, stats.poor_matches, submaps,
                static_cast<int>(*repeat));
  table += line;
  report.table = table;
  report.cases.push_back({{"log", log_path},
                          {"scan", scan_mode},
                          {"odometry", odometry_mode},
                          {"seed", ctx.seed},
                          {"scans", scans.size()},
                          {"distance_m", distance},
                          {"data_s", data_s},
                          {"submaps", submaps},
                          {"run_ms", run_ms}});
  return report;
}

}  // namespace

SuiteInfo SlamSuite() {
  return {"slam",
          "SLAM front end on a CARMEN log: trajectory error against the corrected poses, speed",
          {{"log", "CARMEN log, .log or .log.gz (required; corrected poses are the truth)"},
           {"scan", "full (default) or camera: crop each scan to +-35 deg and 4.5 m"},
           {"odometry", "synthetic (default: the issue's noise model, seeded) or log"},
           {"repeat", "runs of the front end; timings are the median run (default 3)"}},
          RunSlamSuite};
}

}  // namespace autochair::bench
