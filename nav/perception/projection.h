#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Step 5a: the labelled cloud flattened onto the floor plane as cells of edge `cell_size`, m.
// Ignored points (above the chair) project nowhere. A cell holding obstacle or drop-off points
// is not also reported as ground: ground cells are what the camera saw as drivable.
struct ProjectedCells {
  std::vector<Eigen::Vector2f> obstacle;  // cell centres, base frame, m
  std::vector<Eigen::Vector2f> dropoff;
  std::vector<Eigen::Vector2f> ground;
};

ProjectedCells ProjectToCells(const LabeledCloud& cloud, double cell_size);

}  // namespace autochair::nav::perception
