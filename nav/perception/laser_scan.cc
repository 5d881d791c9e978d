#include "nav/perception/laser_scan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autochair::nav::perception {
namespace {

// Ground may stop this short of range_max and still count as seen to it: the last
// decimated rows lie up to ~20 cm apart on the far floor, and noise pushes some past max_range.
constexpr float kClearSlackCells = 4.0f;
constexpr float kClearSlackFraction = 0.08f;
constexpr float kMaxHalfWidth = 0.5f;  // rad; caps the footprint of points next to the origin

}  // namespace

template <typename F>
void ScanProjector::ForEachBin(float x, float y, float range, F&& f) const {
  const int n = bins();
  const float angle = std::atan2(y, x);
  const float half = std::min(kMaxHalfWidth, std::atan2(0.5f * footprint_, range));
  const int first = static_cast<int>(std::floor((angle - half - angle_min_) / increment_));
  const int last = static_cast<int>(std::floor((angle + half - angle_min_) / increment_));
  for (int b = first; b <= last; ++b) f(((b % n) + n) % n);
}

ScanProjector::ScanProjector(const DepthRays& rays, const PerceptionOptions& options,
                             float min_range, float max_range) {
  const int bins =
      std::max(1, static_cast<int>(std::lround(360.0 / options.scan_angle_increment_deg)));
  // The bins tile the circle exactly; the increment differs from the option by < 1/bins.
  increment_ = static_cast<float>(2.0 * std::numbers::pi / bins);
  angle_min_ = static_cast<float>(-std::numbers::pi);
  range_max_ = static_cast<float>(options.scan_range_max);
  cell_size_ = static_cast<float>(options.cell_size);
  footprint_ = cell_size_;
  visible_floor_.assign(bins, 0.0f);
  for (int i = 0; i < rays.size(); ++i) {
    const float depth = rays.floor_depth(i);
    if (!(depth >= min_range && depth <= max_range)) continue;
    const Eigen::Vector3f p = rays.origin() + depth * rays.ray(i);
    const float range = std::hypot(p.x(), p.y());
    ForEachBin(p.x(), p.y(), range,
               [&](int b) { visible_floor_[b] = std::max(visible_floor_[b], range); });
  }
}

LaserScan ScanProjector::Project(const LabeledCloud& cloud, Time stamp) const {
  const int n = bins();
  std::vector<float> nearest(n, LaserScan::kClear);
  std::vector<float> ground_far(n, 0.0f);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const PointLabel label = cloud.labels[i];
    if (label == PointLabel::kIgnored) continue;
    const float range = std::hypot(p.x(), p.y());
    if (label == PointLabel::kGround) {
      ForEachBin(p.x(), p.y(), range,
                 [&](int b) { ground_far[b] = std::max(ground_far[b], range); });
    } else if (range <= range_max_) {
      ForEachBin(p.x(), p.y(), range, [&](int b) { nearest[b] = std::min(nearest[b], range); });
    }
  }
  LaserScan scan;
  scan.stamp = stamp;
  scan.angle_min = angle_min_;
  scan.angle_increment = increment_;
  scan.range_min = 0.0f;  // obstacles are as near as the camera sees; nothing to cut
  scan.range_max = range_max_;
  scan.ranges.resize(n);
  for (int b = 0; b < n; ++b) {
    if (std::isfinite(nearest[b])) {
      scan.ranges[b] = nearest[b];
      continue;
    }
    // +inf promises "clear to range_max": only free floor seen out to there may say so.
    const float slack = std::max(kClearSlackCells * cell_size_, kClearSlackFraction * range_max_);
    const bool seen_clear = visible_floor_[b] > 0.0f && ground_far[b] >= range_max_ - slack;
    scan.ranges[b] = seen_clear ? LaserScan::kClear : LaserScan::kUnknown;
  }
  return scan;
}

bool ScanSeesPast(const LaserScan& scan, const Pose2& sensor, const Eigen::Vector2d& p,
                  double margin) {
  if (scan.ranges.empty() || !(scan.angle_increment > 0)) return false;
  const Eigen::Vector2d local = sensor.inverse() * p;
  const double index = (std::atan2(local.y(), local.x()) - scan.angle_min) / scan.angle_increment;
  if (!(index >= 0) || index >= static_cast<double>(scan.ranges.size())) return false;
  float reading = scan.ranges[static_cast<std::size_t>(index)];
  if (std::isnan(reading)) return false;
  if (std::isinf(reading)) reading = scan.range_max;
  const double d = local.norm();
  return d >= scan.range_min && d + margin <= reading;
}

}  // namespace autochair::nav::perception
