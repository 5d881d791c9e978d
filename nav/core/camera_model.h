#pragma once

#include <Eigen/Geometry>

#include "nav/core/options.h"

namespace autochair::nav {

// Pinhole intrinsics and range of a depth camera. Defaults: Kinect v2 depth (512 x 424).
struct CameraIntrinsics {
  int width = 512;         // pixels
  int height = 424;        // pixels
  double fx = 365.0;       // focal length, pixels
  double fy = 365.0;       // focal length, pixels
  double cx = 255.5;       // principal point, pixels
  double cy = 211.5;       // principal point, pixels
  double min_range = 0.5;  // nearest valid depth, m
  double max_range = 4.5;  // farthest valid depth, m

  template <class V>
  void VisitFields(V& v) {
    v.Field("width", width, "image width, pixels", Range{16, 4096});
    v.Field("height", height, "image height, pixels", Range{16, 4096});
    v.Field("fx", fx, "focal length x, pixels", Range{1, 10000});
    v.Field("fy", fy, "focal length y, pixels", Range{1, 10000});
    v.Field("cx", cx, "principal point x, pixels", Range{0, 4096});
    v.Field("cy", cy, "principal point y, pixels", Range{0, 4096});
    v.Field("min_range", min_range, "nearest valid depth, m", Range{0.05, 10});
    v.Field("max_range", max_range, "farthest valid depth, m", Range{0.1, 20});
  }
  Status Validate() const {
    if (min_range >= max_range) return Status::Error("invalid_config", "min_range >= max_range");
    return Status::Ok();
  }
};

// Where the camera sits on the chair, in the base frame (centre of the drive axle, x forward,
// y left, z up). Defaults: 0.30 m ahead of the axle, 1.20 m up, pitched 25 degrees down.
struct CameraMount {
  double x = 0.30;          // m
  double y = 0.0;           // m
  double z = 1.20;          // m
  double pitch_deg = 25.0;  // downward tilt, degrees (positive looks at the floor)
  double roll_deg = 0.0;    // degrees, positive = camera rolled to its right (clockwise)
  double yaw_deg = 0.0;     // degrees, positive = camera turned left

  template <class V>
  void VisitFields(V& v) {
    v.Field("x", x, "camera position ahead of the axle, m", Range{-2, 2});
    v.Field("y", y, "camera position to the left, m", Range{-2, 2});
    v.Field("z", z, "camera height above the floor, m", Range{0.1, 3});
    v.Field("pitch_deg", pitch_deg, "downward tilt, degrees", Range{-45, 89});
    v.Field("roll_deg", roll_deg, "roll, degrees", Range{-45, 45});
    v.Field("yaw_deg", yaw_deg, "yaw to the left, degrees", Range{-180, 180});
  }

  // Maps points in the camera's optical frame (x right, y down, z forward) into base.
  Eigen::Isometry3d base_T_camera() const;
};

}  // namespace autochair::nav
