#pragma once

#include <vector>

#include "nav/core/pose2.h"
#include "nav/core/time.h"
#include "nav/perception/depth_rays.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Step 5b: the paper's pointcloud_to_laserscan, from the base origin in the base frame, over
// the full circle [-pi, pi) in bins of scan_angle_increment_deg.
//  - A bin's range is that of its nearest obstacle or drop-off point within scan_range_max.
//  - A bin without one is +inf (clear) only when ground was seen along it out to about
//    scan_range_max, and NaN (unknown) otherwise: outside the view, where the floor returned
//    nothing, or where the depth limits stop short of scan_range_max (so keep scan_range_max
//    within the floor the camera can see, as the defaults do).
// Each point covers the bins its cell_size footprint spans, so a wall reads as a wall even when
// the decimated pixels are sparser than the bins.
class ScanProjector {
 public:
  ScanProjector() = default;
  // Precomputes, per bin, the farthest range at which the rays meet the floor plane with a
  // depth inside [min_range, max_range].
  ScanProjector(const DepthRays& rays, const PerceptionOptions& options, float min_range,
                float max_range);

  LaserScan Project(const LabeledCloud& cloud, Time stamp) const;

  int bins() const { return static_cast<int>(visible_floor_.size()); }
  float angle_min() const { return angle_min_; }
  float angle_increment() const { return increment_; }
  // Farthest range with floor in view per bin, m; 0 where the camera sees no floor.
  const std::vector<float>& visible_floor_extent() const { return visible_floor_; }

 private:
  // Calls f(bin) for each bin the footprint of a point at (x, y) covers.
  template <typename F>
  void ForEachBin(float x, float y, float range, F&& f) const;

  float angle_min_ = 0.0f;
  float increment_ = 0.0f;
  float range_max_ = 0.0f;
  float footprint_ = 0.0f;  // m
  float cell_size_ = 0.0f;  // m
  std::vector<float> visible_floor_;
};

// True when the scan saw past p: p (map frame) lies in a bin whose reading reaches at least
// `margin` beyond it (a clear bin reaches range_max). `sensor` is the chair's map pose when the
// scan was taken. Unknown bins and points outside [range_min, range_max] are not seen past.
bool ScanSeesPast(const LaserScan& scan, const Pose2& sensor, const Eigen::Vector2d& p,
                  double margin);

}  // namespace autochair::nav::perception
