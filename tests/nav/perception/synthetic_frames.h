#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/time.h"
#include "nav/perception/perception_types.h"

// Synthetic depth frames of simple analytic scenes, with ground truth per pixel, for the
// perception tests and benchmarks. Scenes are in the base frame of a chair at the origin
// facing +x (x forward, y left, z up, metres); the floor under the chair is z = 0.
namespace autochair::nav::perception::testing {

// Points p with normal . p <= offset are inside.
struct HalfSpace {
  Eigen::Vector3d normal;  // outward, unit
  double offset;
};

// A convex solid (box, wedge, slab) bounded by half-spaces. `label` is the truth of its
// surface: kGround for drivable floor, kObstacle otherwise; rendering turns ground below the
// chair's floor into kDropOff and anything above the chair's height into kIgnored.
struct ConvexSolid {
  std::vector<HalfSpace> faces;
  PointLabel label = PointLabel::kObstacle;
};

// A vertical cylinder with a flat top: poles and table legs.
struct VerticalCylinder {
  Eigen::Vector2d centre;
  double radius = 0.0;
  double z_min = 0.0;
  double z_max = 0.0;
  PointLabel label = PointLabel::kObstacle;
};

struct Scene {
  std::string name;
  std::vector<ConvexSolid> solids;
  std::vector<VerticalCylinder> cylinders;
};

// Axis-aligned box between two corners.
ConvexSolid Box(const Eigen::Vector3d& min, const Eigen::Vector3d& max, PointLabel label);

// The scenes of the perception issue. Every scene has a floor; lengths in metres.
Scene FlatFloor();
Scene WallAhead(double distance);                // wall face at x = distance, 2.5 m tall
Scene StepUp(double height, double distance);    // raised floor from x = distance
Scene StepDown(double height, double distance);  // floor drops by `height` at x = distance
Scene RampUp(double angle_deg, double distance, double rise = 0.4);  // then a plateau
Scene TableAhead(double distance, double top_height, double leg_diameter = 0.03);
Scene PoleAt(double x, double y, double diameter, double height = 2.0);
Scene HoleAhead(double near_x, double far_x, double half_width, double depth);

// A ray hit: distance along the (not necessarily unit) direction, and the surface's truth.
struct RayHit {
  bool hit = false;
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  PointLabel label = PointLabel::kObstacle;
};
RayHit CastRay(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

struct RenderOptions {
  CameraIntrinsics intrinsics;
  CameraMount mount;
  bool noise = false;             // axial noise sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2, m
  std::uint32_t seed = 1;         // of the noise
  double sensor_max_depth = 8.0;  // m; farther surfaces return 0 (the camera's own limit)
  Time stamp{};
  std::uint64_t sequence = 0;
  // Truth thresholds (the chair's): above max_height ignored, ground lower than
  // -max_step_down is a drop-off.
  double max_obstacle_height = 1.5;
  double max_step_down = 0.03;
};

struct RenderedFrame {
  RgbdFrame frame;
  // Per full-resolution pixel, from the noise-free hit:
  std::vector<std::uint8_t> hit;             // 1 where the camera returned a depth
  std::vector<PointLabel> truth;             // meaningful where hit
  std::vector<Eigen::Vector3f> truth_point;  // base frame, m; NaN where no hit
  std::vector<float> truth_depth;            // optical depth, m; 0 where no hit
  // Where the rays of drop-off pixels crossed z = 0 (the missing floor), base frame.
  std::vector<Eigen::Vector3f> truth_dropoff_edges;
};

RenderedFrame Render(const Scene& scene, const RenderOptions& options);

// Horizontal range from the base origin at `angle` (rad, CCW from +x) to the first obstacle
// surface between `z_low` and `z_high` (sampled every 5 cm); +inf if none within max_range.
double ObstacleRangeAlong(const Scene& scene, double angle, double z_low, double z_high,
                          double max_range);

}  // namespace autochair::nav::perception::testing
