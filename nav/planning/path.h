#pragma once

#include <vector>

#include "nav/core/pose2.h"

namespace autochair::nav::planning {

// A planned path in the map frame: poses from the start to the goal, each heading along the
// path (the first is the start pose, the last the goal pose with their own yaws).
struct Path {
  std::vector<Pose2> poses;
  double length = 0.0;  // m, along the poses' positions
};

// The polyline length through the poses' positions, m.
inline double PolylineLength(const std::vector<Pose2>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    length += (poses[i].translation() - poses[i - 1].translation()).norm();
  }
  return length;
}

}  // namespace autochair::nav::planning
