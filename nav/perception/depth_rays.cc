#include "nav/perception/depth_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autochair::nav::perception {

DepthRays::DepthRays(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& base_T_camera,
                     int decimation)
    : full_width_(intrinsics.width),
      full_height_(intrinsics.height),
      width_(DecimatedSize(intrinsics.width, StridesFor(decimation).x)),
      height_(DecimatedSize(intrinsics.height, StridesFor(decimation).y)),
      decimation_(decimation),
      stride_x_(StridesFor(decimation).x),
      stride_y_(StridesFor(decimation).y),
      pixel_angle_(static_cast<float>(std::max(stride_x_, stride_y_) /
                                      std::min(intrinsics.fx, intrinsics.fy))),
      origin_(base_T_camera.translation().cast<float>()) {
  const Eigen::Matrix3d rotation = base_T_camera.linear();
  rays_.resize(size());
  floor_depth_.resize(size());
  vertical_fraction_.resize(size());
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const int i = v * width_ + u;
      // Optical ray with unit z: the camera's depth value is its length along the axis.
      const Eigen::Vector3d optical((u * stride_x_ - intrinsics.cx) / intrinsics.fx,
                                    (v * stride_y_ - intrinsics.cy) / intrinsics.fy, 1.0);
      const Eigen::Vector3d ray = rotation * optical;
      rays_[i] = ray.cast<float>();
      floor_depth_[i] = ray.z() < 0.0
                            ? static_cast<float>(-base_T_camera.translation().z() / ray.z())
                            : std::numeric_limits<float>::infinity();
      vertical_fraction_[i] = static_cast<float>(std::abs(ray.z()) / ray.norm());
    }
  }
}

}  // namespace autochair::nav::perception
