#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "nav/core/status.h"
#include "nav/core/time.h"

namespace autochair::nav::perception {

// What a point of the filtered cloud is.
enum class PointLabel : std::uint8_t {
  kGround = 0,    // floor the chair can drive on
  kObstacle = 1,  // something between the floor and the chair's height
  kDropOff = 2,   // floor missing or lower than max_step_down: a negative obstacle
  kIgnored = 3,   // above the chair's height (ceilings, door headers above it)
};

// A filtered, labelled cloud in the base frame (x forward, y left, z up, metres).
struct LabeledCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<PointLabel> labels;  // one per point
};

// A planar laser scan in the base frame, as pointcloud_to_laserscan makes it from the obstacle
// cloud: bin i covers [angle_min + i*increment, angle_min + (i+1)*increment), angles counter-
// clockwise from +x. A bin with no obstacle holds +infinity when the camera saw free floor
// along it up to range_max (clear to there), and NaN when it saw nothing (unknown).
struct LaserScan {
  Time stamp{};
  float angle_min = 0.0f;        // rad
  float angle_increment = 0.0f;  // rad
  float range_min = 0.0f;        // m
  float range_max = 0.0f;        // m
  std::vector<float> ranges;     // m, from the base origin

  static constexpr float kClear = std::numeric_limits<float>::infinity();
  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
};

// One frame's result: everything downstream (costmaps, SLAM, doors) reads from here.
struct PerceptionFrame {
  Time stamp{};                                 // the camera frame's capture time
  LabeledCloud cloud;                           // filtered points with labels, base frame
  std::vector<Eigen::Vector2f> obstacle_cells;  // centres of 2D cells holding obstacle points
  std::vector<Eigen::Vector2f> dropoff_cells;   // centres of 2D cells that are drop-offs
  std::vector<Eigen::Vector2f> ground_cells;    // centres of 2D cells seen as drivable floor
  float cell_size = 0.05f;                      // of the three lists above, m
  LaserScan scan;
};

}  // namespace autochair::nav::perception
