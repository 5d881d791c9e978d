#pragma once

#include <Eigen/Core>
#include <vector>

namespace autochair::nav::slam {

// One planar range scan in the base frame (the sensor sits at the base origin, looking along x):
// beam i points at angle_min + i * angle_increment (radians, counter-clockwise from x).
// A range that is not finite or not positive is "no return".
struct RangeScan {
  double angle_min = 0.0;        // rad
  double angle_increment = 0.0;  // rad
  std::vector<float> ranges;     // m
  double stamp_s = 0.0;          // s (the log's clock)
};

// The returns within [min_range, max_range] as points in the base frame, metres.
std::vector<Eigen::Vector2f> ScanToPoints(const RangeScan& scan, double min_range,
                                          double max_range);

}  // namespace autochair::nav::slam
