#include "nav/slam/local_slam.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {

Status LocalSlamOptions::Validate() const {
  if (Status s = CheckOptionRanges(*this); !s.ok()) return s;
  if (Status s = submap.Validate(); !s.ok())
    return Status::Error(s.code(), "submap." + s.message());
  if (Status s = refinement.Validate(); !s.ok()) {
    return Status::Error(s.code(), "refinement." + s.message());
  }
  if (Status s = icp.Validate(); !s.ok()) return Status::Error(s.code(), "icp." + s.message());
  if (min_range_m >= max_range_m) {
    return Status::Error("invalid_config", "min_range_m must be below max_range_m");
  }
  if (min_linear_window_m > max_linear_window_m) {
    return Status::Error("invalid_config", "min_linear_window_m exceeds max_linear_window_m");
  }
  if (min_angular_window_deg > max_angular_window_deg) {
    return Status::Error("invalid_config", "min_angular_window_deg exceeds max_angular_window_deg");
  }
  return Status::Ok();
}

LocalSlam::LocalSlam(const LocalSlamOptions& options)
    : options_(options), inserter_(options.submap) {
  assert(options.Validate().ok());
}

PosePrior LocalSlam::PriorFor(const Pose2& prediction, const Pose2& step) const {
  const LocalSlamOptions& o = options_;
  const double d = std::hypot(step.x(), step.y());
  PosePrior prior;
  prior.pose = prediction;
  prior.sigma_rad = DegToRad(o.odom_rotation_sigma_deg_per_m) * d +
                    o.odom_rotation_sigma_per_rad * std::abs(step.yaw()) +
                    DegToRad(std::abs(o.odom_heading_bias_deg_per_m)) * d;
  prior.sigma_m = o.odom_translation_sigma_per_m * d + 0.5 * d * prior.sigma_rad;
  // A standing chair still jitters a little: never trust odometry below a millimetre.
  prior.sigma_m = std::max(prior.sigma_m, 1e-3);
  prior.sigma_rad = std::max(prior.sigma_rad, DegToRad(0.05));
  return prior;
}

SearchWindow LocalSlam::WindowFor(const Pose2& step) const {
  const LocalSlamOptions& o = options_;
  const PosePrior prior = PriorFor(Pose2(), step);
  const double sigma_t = prior.sigma_m, sigma_r = prior.sigma_rad;
  SearchWindow w;
  w.linear_m = std::clamp(o.window_sigmas * sigma_t, o.min_linear_window_m, o.max_linear_window_m);
  w.angular_rad = std::clamp(o.window_sigmas * sigma_r, DegToRad(o.min_angular_window_deg),
                             DegToRad(o.max_angular_window_deg));
  // The prior only breaks ties: as wide as the window itself.
  w.prior_sigma_m = std::max(w.linear_m, 1e-3);
  w.prior_sigma_rad = std::max(w.angular_rad, 1e-3);
  return w;
}

LocalSlamResult LocalSlam::AddScan(const RangeScan& scan, const Pose2& odom_T_base) {
  const std::vector<Eigen::Vector2f> points =
      ScanToPoints(scan, options_.min_range_m, options_.max_range_m);
  LocalSlamResult result;
  result.points = static_cast<int>(points.size());
  ++stats_.scans;
  if (trajectory_.empty()) {
    result.map_T_base = result.prediction = odom_T_base;
  } else {
    const Pose2 step = Pose2::Between(last_odom_, odom_T_base);
    result.prediction = result.map_T_base = trajectory_.back() * step;
    const Submap& target = submaps_[first_active_];  // the fullest active submap
    if (result.points < options_.min_points) {
      ++stats_.too_few_points;
    } else if (!target.grid.empty()) {
      SearchWindow window = WindowFor(step);
      window.angular_step_rad = std::max(DegToRad(options_.min_angular_step_deg),
                                         AngularStepFor(points, options_.submap.resolution));
      const CorrelativeMatch coarse =
          CorrelativeSearch(target.grid, points, result.prediction, window);
      result.score = coarse.score;
      if (coarse.score < options_.min_match_score) {
        ++stats_.poor_matches;
      } else {
        const Pose2 refined =
            RefinePose(target.grid, points, coarse.pose, result.prediction, options_.refinement)
                .pose;
        result.map_T_base = RefineIcp(target.returns, points, refined,
                                      PriorFor(result.prediction, step), options_.icp)
                                .pose;
        result.matched = true;
        ++stats_.matched;
      }
    }
  }
  Insert(result.map_T_base, points);
  trajectory_.push_back(result.map_T_base);
  last_odom_ = odom_T_base;
  return result;
}

void LocalSlam::Insert(const Pose2& pose, const std::vector<Eigen::Vector2f>& points) {
  const int full = options_.submap.scans_per_submap;
  // A new submap starts when the newest is half full, so the matcher's (the oldest active one)
  // always holds between half and all of `full` scans once the first is half full.
  if (first_active_ == submaps_.size() || submaps_.back().scans >= full / 2) {
    submaps_.emplace_back(options_.submap.resolution);
  }
  hits_.clear();
  for (const Eigen::Vector2f& p : points) hits_.push_back(pose * p.cast<double>());
  for (std::size_t i = first_active_; i < submaps_.size(); ++i) {
    inserter_.Insert(pose.translation(), hits_, submaps_[i].grid);
    for (const Eigen::Vector2d& h : hits_) submaps_[i].returns.Add(h);
    ++submaps_[i].scans;
  }
  while (first_active_ < submaps_.size() && submaps_[first_active_].scans >= full) {
    submaps_[first_active_].finished = true;
    ++first_active_;
  }
}

}  // namespace autochair::nav::slam
