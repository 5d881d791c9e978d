#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/perception/depth_rays.h"
#include "nav/perception/organized_cloud.h"

namespace autochair::nav::perception {

// Metric span of the image-space normal estimate, m. Wide enough that the far floor's depth
// noise (about 2.6 cm at 4 m) tilts a normal by well under the 20° ground threshold, narrow
// enough that a surface's normal is spoiled only within about a voxel of its edges.
inline constexpr float kDefaultNormalWindow = 0.10f;

// Local surface of every point of the organised cloud.
struct LocalSurfaces {
  // Unit normals facing the camera; NaN where there are not enough valid neighbours.
  std::vector<Eigen::Vector3f> normals;
  // The points with their depth noise averaged over the neighbours on the same surface
  // (same size and validity as the input cloud's points).
  std::vector<Eigen::Vector3f> points;
};

// Normals come from image-space neighbours, not a kd-tree: the cross product of the horizontal
// and vertical differences of the points k pixels away on either side, averaged with the same
// over the two diagonals, where k is chosen per pixel so that the neighbours are about `window`
// metres apart whatever the depth and decimation. A symmetric pair is used only when it lies on
// the centre's surface (the second difference of 1/depth, zero on any plane, stays within the
// noise); otherwise a one-sided difference replaces it, so steps, corners and silhouettes do
// not tilt the normals of the surfaces beside them. The same pairs denoise the depth.
LocalSurfaces EstimateSurfaces(const OrganizedCloud& cloud, const DepthRays& rays,
                               float window = kDefaultNormalWindow);

}  // namespace autochair::nav::perception
