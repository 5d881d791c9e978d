#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/slam/correlative_search.h"
#include "nav/slam/icp_refinement.h"
#include "nav/slam/pose_refinement.h"
#include "nav/slam/range_scan.h"
#include "nav/slam/submap.h"

namespace autochair::nav::slam {

// The local SLAM front end (no loop closure): each scan's pose is predicted from the wheel
// odometry step since the previous scan, searched for around the prediction in the current
// submap (correlative search), refined on the interpolated grid, and the scan is written into
// the active submaps at that pose.
struct LocalSlamOptions {
  double min_range_m = 0.1;   // nearer returns are dropped (the chair's own parts), m
  double max_range_m = 25.0;  // farther returns are dropped (no return, or too coarse in angle), m
  SubmapOptions submap;
  PoseRefinementOptions refinement;
  IcpOptions icp;

  // The search window grows with the odometry step's expected error: window_sigmas times
  //   sigma_t = odom_translation_sigma_per_m * d + d * sigma_r / 2   (heading error swings it)
  //   sigma_r = odom_rotation_sigma_deg_per_m * d + odom_rotation_sigma_per_rad * |turn|
  //             + |odom_heading_bias_deg_per_m| * d
  // clamped to the min/max windows below (d: step length, m).
  double odom_translation_sigma_per_m = 0.02;  // m/m
  double odom_rotation_sigma_deg_per_m = 1.0;  // deg/m
  double odom_rotation_sigma_per_rad = 0.02;   // rad/rad
  double odom_heading_bias_deg_per_m = 0.3;    // deg/m
  double window_sigmas = 4.0;
  double min_linear_window_m = 0.1;
  double max_linear_window_m = 0.5;
  double min_angular_window_deg = 2.0;
  double max_angular_window_deg = 20.0;
  double min_angular_step_deg = 0.1;  // the derived step is never finer than this, deg

  int min_points = 10;            // fewer returns: the prediction stands
  double min_match_score = 0.15;  // a best match scoring less (0..1): the prediction stands

  template <class V>
  void VisitFields(V& v) {
    v.Field("min_range_m", min_range_m, "nearest return used, m", Range{0, 10});
    v.Field("max_range_m", max_range_m, "farthest return used, m", Range{0.5, 100});
    v.Section("submap", submap, "how scans are written into submaps");
    v.Section("refinement", refinement, "refinement of matched poses on the grid");
    v.Section("icp", icp, "sub-cell refinement of matched poses on the returns");
    v.Field("odom_translation_sigma_per_m", odom_translation_sigma_per_m,
            "odometry translation error per metre, m/m", Range{0, 1});
    v.Field("odom_rotation_sigma_deg_per_m", odom_rotation_sigma_deg_per_m,
            "odometry heading error per metre, deg/m", Range{0, 90});
    v.Field("odom_rotation_sigma_per_rad", odom_rotation_sigma_per_rad,
            "odometry heading error per radian turned", Range{0, 1});
    v.Field("odom_heading_bias_deg_per_m", odom_heading_bias_deg_per_m,
            "odometry heading drift per metre, deg/m", Range{-90, 90});
    v.Field("window_sigmas", window_sigmas, "search window in odometry sigmas", Range{0, 20});
    v.Field("min_linear_window_m", min_linear_window_m, "smallest translation window, m",
            Range{0, 5});
    v.Field("max_linear_window_m", max_linear_window_m, "largest translation window, m",
            Range{0, 5});
    v.Field("min_angular_window_deg", min_angular_window_deg, "smallest rotation window, deg",
            Range{0, 180});
    v.Field("max_angular_window_deg", max_angular_window_deg, "largest rotation window, deg",
            Range{0, 180});
    v.Field("min_angular_step_deg", min_angular_step_deg, "finest rotation step, deg",
            Range{0.01, 10});
    v.Field("min_points", min_points, "fewest returns to match a scan", Range{1, 100000});
    v.Field("min_match_score", min_match_score, "lowest accepted match score", Range{0, 1});
  }
  Status Validate() const;
};

// What happened to one scan.
struct LocalSlamResult {
  Pose2 map_T_base;      // the estimate
  Pose2 prediction;      // from odometry alone
  bool matched = false;  // false: too few points, nothing to match against, or a poor match
  double score = 0.0;    // the correlative match's score, 0..1
  int points = 0;        // returns used
};

struct LocalSlamStats {
  int scans = 0;
  int matched = 0;
  int too_few_points = 0;
  int poor_matches = 0;
};

class LocalSlam {
 public:
  // `options` must pass Validate() (debug builds abort otherwise).
  explicit LocalSlam(const LocalSlamOptions& options);

  // One scan with the wheel odometry pose at its time (odom_T_base, any odom frame). The map
  // frame is the odom frame at the first scan.
  LocalSlamResult AddScan(const RangeScan& scan, const Pose2& odom_T_base);

  const std::vector<Pose2>& trajectory() const { return trajectory_; }  // map_T_base per scan
  const std::deque<Submap>& submaps() const { return submaps_; }        // oldest first
  const LocalSlamStats& stats() const { return stats_; }
  const LocalSlamOptions& options() const { return options_; }

  // The search window for an odometry step, and the step's expected error (exposed for tests).
  SearchWindow WindowFor(const Pose2& odometry_step) const;
  PosePrior PriorFor(const Pose2& prediction, const Pose2& odometry_step) const;

 private:
  void Insert(const Pose2& pose, const std::vector<Eigen::Vector2f>& points);

  LocalSlamOptions options_;
  RangeInserter inserter_;
  std::deque<Submap> submaps_;
  std::size_t first_active_ = 0;  // submaps_[first_active_ ..] take new scans
  std::vector<Pose2> trajectory_;
  Pose2 last_odom_;
  LocalSlamStats stats_;
  std::vector<Eigen::Vector2d> hits_;  // scratch: the current scan in the map frame
};

}  // namespace autochair::nav::slam
