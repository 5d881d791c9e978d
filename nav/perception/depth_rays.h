#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/perception/perception_options.h"

namespace autochair::nav::perception {

// Size of one axis of the decimated image: pixels 0, s, 2s, ... of the full image are kept,
// with the axis' stride s from StridesFor(PerceptionOptions::decimation).
constexpr int DecimatedSize(int full, int stride) { return (full + stride - 1) / stride; }

// Per-pixel rays of the decimated depth image in the base frame, computed once per camera so
// that back-projecting a frame is one multiply-add per pixel: point = origin + depth * ray(i),
// where depth is the optical-axis depth the camera reports (the ray has unit optical z).
class DepthRays {
 public:
  DepthRays() = default;
  DepthRays(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& base_T_camera,
            int decimation);

  int full_width() const { return full_width_; }
  int full_height() const { return full_height_; }
  int width() const { return width_; }    // decimated
  int height() const { return height_; }  // decimated
  int decimation() const { return decimation_; }
  int stride_x() const { return stride_x_; }  // full-image pixels between kept columns
  int stride_y() const { return stride_y_; }  // full-image pixels between kept rows
  int size() const { return width_ * height_; }

  // Index into the full-resolution image of decimated pixel i.
  int SourceIndex(int i) const {
    return (i / width_) * stride_y_ * full_width_ + (i % width_) * stride_x_;
  }

  const Eigen::Vector3f& origin() const { return origin_; }  // camera centre in base, m
  const Eigen::Vector3f& ray(int i) const { return rays_[i]; }
  // Optical depth at which ray i meets the floor plane z = 0; +inf when it never does.
  float floor_depth(int i) const { return floor_depth_[i]; }
  // |vertical component| of the unit ray: scales axial depth noise into height noise.
  float vertical_fraction(int i) const { return vertical_fraction_[i]; }
  // Angle between neighbouring decimated pixels at the image centre (the wider axis), rad.
  float pixel_angle() const { return pixel_angle_; }

 private:
  int full_width_ = 0;
  int full_height_ = 0;
  int width_ = 0;
  int height_ = 0;
  int decimation_ = 1;
  int stride_x_ = 1;
  int stride_y_ = 1;
  float pixel_angle_ = 0.0f;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  std::vector<Eigen::Vector3f> rays_;
  std::vector<float> floor_depth_;
  std::vector<float> vertical_fraction_;
};

}  // namespace autochair::nav::perception
