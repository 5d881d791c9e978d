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

// EstimateSurfaces for a stream of frames: keeps its scratch buffers and the per-depth
// constants (window span, depth tolerances; the camera's depths are whole millimetres, so they
// are tabulated once per millimetre) from call to call. Same results as EstimateSurfaces.
class SurfaceEstimator {
 public:
  // Writes the surfaces of `cloud` into `out`, reusing its buffers.
  void Estimate(const OrganizedCloud& cloud, const DepthRays& rays, float window,
                LocalSurfaces& out);

  // Per-depth constants of the neighbourhood test (see normals.cc).
  struct DepthConstants {
    float depth = 0.0f;              // m, the depth these are for
    float jump_per_pixel = 0.0f;     // m per pixel of offset
    float allowed_k = 0.0f;          // depth tolerance at offset k, m
    float allowed_2k = 0.0f;         // at 2k, m
    float allowed_4k = 0.0f;         // at 4k, m
    float inverse_tolerance = 0.0f;  // allowed second difference of 1/depth, 1/m
    int k = 1;                       // neighbour offset, pixels
  };

 private:
  void Tabulate(float window, float pixel_angle, int max_k, float max_depth);

  std::vector<float> depth_;           // per pixel: depth of a valid point, NaN elsewhere
  std::vector<float> inverse_;         // per pixel: 1 / depth of a valid point, NaN elsewhere
  std::vector<DepthConstants> by_mm_;  // index: depth in whole millimetres
  float window_ = 0.0f;
  float pixel_angle_ = 0.0f;
  int max_k_ = 0;
};

}  // namespace autochair::nav::perception
