#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace autochair::nav::perception {

// The decimated depth image back-projected into the base frame, still in image order so that
// neighbours in the image are neighbours in space (normals and region growing use that instead
// of kd-tree searches).
struct OrganizedCloud {
  int width = 0;                        // decimated pixels
  int height = 0;                       // decimated pixels
  float min_range = 0.0f;               // depth limits the points were cut to, m
  float max_range = 0.0f;               // m
  std::vector<Eigen::Vector3f> points;  // base frame, m; NaN where the depth is unusable
  // Optical depth of every return, m, kept even when outside the range limits (a return beyond
  // max_range where the floor should be nearer reveals a hole); 0 = no return.
  std::vector<float> depth;
  int valid_count = 0;  // points inside the range limits

  bool valid(int i) const { return !std::isnan(points[i].x()); }
};

}  // namespace autochair::nav::perception
