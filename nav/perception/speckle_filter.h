#pragma once

#include <vector>

#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Drops obstacle points whose 2D cell (edge `cell_size`, base frame) holds fewer than
// `min_support` obstacle points. A real surface returns many pixels per 5 cm cell at any range
// the camera reaches (a 3 cm pole at 4.5 m still spans dozens of rows); the multipath returns
// of shiny surfaces and the rare mixed pixel left at an edge scatter one or two points per cell,
// which would otherwise stand as phantom obstacles. Run it on the per-pixel cloud, before the
// voxel filter merges points. Returns the number of points dropped.
int RemoveObstacleSpeckles(LabeledCloud& cloud, double cell_size, int min_support);

// RemoveObstacleSpeckles for a stream of frames: keeps its cell counts between calls (cleared
// cell by cell, not as a whole). Same results.
class SpeckleFilter {
 public:
  int Remove(LabeledCloud& cloud, double cell_size, int min_support);

 private:
  std::vector<int> counts_;  // per 2D cell, zero between calls
  std::vector<int> cell_;    // per point: its cell, or -1
};

}  // namespace autochair::nav::perception
