#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "nav/core/time.h"

namespace autochair::nav::costmap {

// A planar range scan already placed in the map frame (the executive converts perception's
// LaserScan: angle_min += the scan origin's yaw in the map). Bin i looks along
// angle_min + i * angle_increment from the observation's origin.
struct ClearingScan {
  double angle_min = 0.0;        // rad, map frame
  double angle_increment = 0.0;  // rad
  double range_max = 0.0;        // m: +inf bins are free out to here
  // m per bin: +inf = free to range_max, NaN = unknown (clears nothing), finite = obstacle hit.
  std::vector<float> ranges;

  static constexpr float kClear = std::numeric_limits<float>::infinity();
  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
};

// One perception frame for the obstacle layer, in the map frame.
// A disc known free now (where a tracked person walked and has left), m.
struct FreeDisc {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

struct ObstacleObservation {
  Time stamp{};                                      // capture time
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // where the scan's rays start, m
  std::vector<Eigen::Vector2d> points;               // obstacle cell centres to mark, m
  ClearingScan scan;                                 // rays that clear free space
  // Cleared after the rays and before the marks: a person's marks out of view (seen from the
  // side, then passed) no ray would clear, and they close corridors for good.
  std::vector<FreeDisc> vacated;
};

// The 3D obstacle memory projected to the floor: the centres of the occupied 2D cells, map
// frame. Each update replaces the previous one.
struct ProjectedObstacles {
  Time stamp{};
  std::vector<Eigen::Vector2d> cells;  // m
};

}  // namespace autochair::nav::costmap
