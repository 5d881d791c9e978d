#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "nav/doors/door_options.h"
#include "nav/doors/door_types.h"

namespace autochair::nav::doors {

// The detector's two views of its input: `full` keeps every usable point (edges and the
// opening checks are measured on it), `coarse` is `full` through a voxel grid of voxel_leaf
// (the plane and cluster search runs on it, for speed).
struct PreparedCloud {
  std::vector<Eigen::Vector3f> full;
  std::vector<Eigen::Vector3f> coarse;
};

// Drops non-finite points, floor points (below floor_clearance) and points beyond the
// request's approach cut, then voxels (pcl::VoxelGrid) unless voxel_leaf is 0.
PreparedCloud PrepareCloud(std::span<const Eigen::Vector3f> points, const DetectRequest& request,
                           const DoorOptions& options);

}  // namespace autochair::nav::doors
