#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/doors/door_options.h"
#include "nav/doors/wall_line.h"

namespace autochair::nav::doors {

// One piece of wall between gaps, as an interval of along-wall coordinates (m).
struct WallSegment {
  float t_min = 0.0f;
  float t_max = 0.0f;
  int size = 0;  // points (of the clustered, voxelled band)
};

// A wall as the candidate searches see it.
struct WallView {
  WallLine line;
  std::vector<WallSegment> segments;  // sorted by t_min
  std::vector<float> band_t;          // along-wall coordinates of the full-resolution band, sorted
};

// Step 2: the band points split into segments by Euclidean cluster extraction on a kd-tree
// (cluster_tolerance, cluster_min_size, cluster_max_size), sorted by t_min.
std::vector<WallSegment> ClusterWall(const std::vector<Eigen::Vector3f>& band, const WallLine& line,
                                     const DoorOptions& options);

// The view of a wall: segments of the coarse band, along-wall coordinates of the full band.
WallView MakeWallView(const WallLine& line, const std::vector<Eigen::Vector3f>& coarse_band,
                      const std::vector<Eigen::Vector3f>& full_band, const DoorOptions& options);

// Full-resolution band points within [t_min - pad, t_max + pad] of a segment.
int CountBandPoints(const WallView& view, const WallSegment& segment, float pad);

}  // namespace autochair::nav::doors
