#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "nav/doors/door_options.h"
#include "nav/doors/wall_line.h"

namespace autochair::nav::doors {

// The most prominent vertical plane of a cloud: its trace and its inliers (indices into the
// cloud searched, every height).
struct WallFit {
  WallLine line;
  std::vector<int> inliers;
};

// Step 1: RANSAC (PCL's parallel-plane model with the z axis, so the plane's normal is within
// vertical_tolerance_deg of horizontal) with ransac_distance, refined by least squares over the
// inliers. nullopt when no plane has min_wall_points inliers. `seed` fixes the sampling.
std::optional<WallFit> FindWall(const std::vector<Eigen::Vector3f>& points,
                                const Eigen::Vector2f& viewpoint, const DoorOptions& options,
                                unsigned seed);

// The points of `points` in the wall midsection: between band_min_z and band_max_z, at most
// ransac_distance in front of the wall and at most `behind` (m) behind it.
std::vector<Eigen::Vector3f> WallBand(const std::vector<Eigen::Vector3f>& points,
                                      const WallLine& line, float behind,
                                      const DoorOptions& options);

// `points` without the listed indices (sorted or not).
std::vector<Eigen::Vector3f> RemoveIndices(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<int>& indices);

}  // namespace autochair::nav::doors
