#pragma once

// Analytic scenes for the memory and reference-pipeline tests: a floor plane z = 0 and
// axis-aligned boxes, rendered into depth images by casting one ray per pixel.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/core/rgbd_frame.h"

namespace autochair::nav::perception::testing {

struct Box {
  Eigen::Vector3d min;  // m, world frame
  Eigen::Vector3d max;  // m
};

struct Scene {
  bool floor = true;  // the plane z = 0
  std::vector<Box> boxes;
};

// Distance along d (any length) from o to the first surface, or +inf.
inline double CastRay(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  if (scene.floor && d.z() < 0 && o.z() > 0) best = -o.z() / d.z();
  for (const Box& b : scene.boxes) {
    double t0 = 0.0;
    double t1 = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int i = 0; i < 3 && !miss; ++i) {
      if (std::abs(d[i]) < 1e-12) {
        miss = o[i] < b.min[i] || o[i] > b.max[i];
        continue;
      }
      double a = (b.min[i] - o[i]) / d[i];
      double c = (b.max[i] - o[i]) / d[i];
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
      miss = t0 > t1;
    }
    if (!miss && t0 > 0 && t0 < best) best = t0;
  }
  return best;
}

// A depth frame of the scene seen by a camera at world_T_camera (optical frame). Depths beyond
// the intrinsics' max_range read 0, as a camera reports no return.
inline RgbdFrame Render(const Scene& scene, const CameraIntrinsics& k,
                        const Eigen::Isometry3d& world_T_camera) {
  RgbdFrame frame;
  frame.intrinsics = k;
  frame.depth_mm.assign(static_cast<std::size_t>(k.width) * k.height, 0);
  const Eigen::Vector3d o = world_T_camera.translation();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      // With optical z = 1, the ray parameter is the depth.
      const Eigen::Vector3d d =
          world_T_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double depth = CastRay(scene, o, d);
      if (depth <= k.max_range) {
        frame.depth_mm[static_cast<std::size_t>(v) * k.width + u] =
            static_cast<std::uint16_t>(std::lround(depth * 1000.0));
      }
    }
  }
  return frame;
}

// The chair at (x, y, yaw) on the floor as a 3D transform, world_T_base.
inline Eigen::Isometry3d ChairPose(double x, double y, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, 0.0);
  return t;
}

// Points of every n-th pixel in the world frame, split by height: above `obstacle_z` they are
// obstacles, else floor (a stand-in for the pipeline's labels in memory tests).
struct SplitCloud {
  std::vector<Eigen::Vector3f> obstacles;
  std::vector<Eigen::Vector3f> floor;
};
inline SplitCloud BackProject(const RgbdFrame& frame, const Eigen::Isometry3d& world_T_camera,
                              int n, double obstacle_z = 0.05) {
  SplitCloud out;
  const CameraIntrinsics& k = frame.intrinsics;
  for (int v = 0; v < k.height; v += n) {
    for (int u = 0; u < k.width; u += n) {
      const std::uint16_t mm = frame.depth_mm[static_cast<std::size_t>(v) * k.width + u];
      if (mm == 0) continue;
      const double z = mm / 1000.0;
      const Eigen::Vector3d p =
          world_T_camera * Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      (p.z() > obstacle_z ? out.obstacles : out.floor).push_back(p.cast<float>());
    }
  }
  return out;
}

}  // namespace autochair::nav::perception::testing
