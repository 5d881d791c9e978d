#include "nav/slam/range_scan.h"

#include <cmath>

namespace autochair::nav::slam {

std::vector<Eigen::Vector2f> ScanToPoints(const RangeScan& scan, double min_range,
                                          double max_range) {
  std::vector<Eigen::Vector2f> points;
  points.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r) || r <= 0.0f || r < min_range || r > max_range) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    points.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)));
  }
  return points;
}

}  // namespace autochair::nav::slam
