#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hw/sim/camera/ray_caster.h"
#include "hw/sim/scene.h"
#include "nav/core/camera_model.h"
#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/time.h"

namespace autochair::hw::sim {

// The simulated RGB-D camera: the Kinect v2 model of ../shared/specs/world-format.md.
// Depth is ray cast from the Scene (optical z, mm, 0 = no return) with axial noise, flying
// pixels at depth edges and the material effects (metal dropout and multipath, glass
// pass-through, black dropout with range); the colour image is registered (same rays) and
// procedurally textured. Per pixel it also reports the true first hit, for scoring perception.

struct DepthCameraOptions {
  nav::CameraIntrinsics intrinsics;  // defaults: Kinect v2 depth, 512 x 424, 0.5-4.5 m
  nav::CameraMount mount;            // defaults: 0.30 m ahead of the axle, 1.20 m up, 25 deg down
  bool noise = true;                 // axial noise sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m
  bool flying_pixels = true;         // mixed depths at depth edges
  bool material_effects = true;      // metal, glass and black effects of the spec
  bool render_rgb = true;            // the registered colour image (else rgb stays empty)
  double flying_pixel_min_jump_m = 0.15;  // depth jump to a neighbour that makes an edge, m
  double flying_pixel_probability = 0.5;  // chance that an edge pixel returns a mixed depth
  double rgb_max_depth_m = 12.0;  // the colour image shows surfaces up to this optical depth, m
  double grid_cell_m = 0.5;       // cell side of the spatial index, m
  // How Render finds each pixel's first hit: "raster" walks each candidate's projected row
  // spans (scanline order), "raycast" tests each pixel against its screen tile's list. Both run
  // the same exact ray-primitive test in the same order, so they give the same bytes.
  std::string renderer = "raster";

  template <class V>
  void VisitFields(V& v) {
    v.Section("intrinsics", intrinsics, "pinhole model and valid depth range");
    v.Section("mount", mount, "camera pose on the chair's base frame");
    v.Field("noise", noise, "axial depth noise of the Kinect v2 model");
    v.Field("flying_pixels", flying_pixels, "mixed depths at depth edges");
    v.Field("material_effects", material_effects, "metal, glass and black depth effects");
    v.Field("render_rgb", render_rgb, "render the registered colour image");
    v.Field("flying_pixel_min_jump_m", flying_pixel_min_jump_m,
            "depth jump to a neighbour that counts as an edge, m", nav::Range{0.01, 5});
    v.Field("flying_pixel_probability", flying_pixel_probability,
            "chance that an edge pixel returns a mixed depth", nav::Range{0, 1});
    v.Field("rgb_max_depth_m", rgb_max_depth_m,
            "the colour image shows surfaces up to this optical depth, m", nav::Range{0.5, 200});
    v.Field("grid_cell_m", grid_cell_m, "cell side of the ray caster's spatial index, m",
            nav::Range{0.05, 20});
    v.OneOf("renderer", renderer, "first-hit search: scanline spans or per-tile ray casting",
            {"raster", "raycast"});
  }
  nav::Status Validate() const;
};

// The first surface along a world ray.
struct RayHit {
  double distance = 0;                                // along the ray, m
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // world, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, unit, facing the ray
  HitClass hit_class = HitClass::kNothing;
  Material material = Material::kPaint;
  int surface_id = 0;  // the solid's; floor surfaces: see ray_caster.h (negative)
};

// One rendered frame with its ground truth.
struct SimCameraFrame {
  nav::RgbdFrame frame;  // what a real camera would give
  // Per pixel (row-major from the top), what the ray hit first: true geometry, before
  // dropouts, glass pass-through and noise (a glass pane is what the ray hit, even when the
  // depth pixel returns the wall behind it); kNothing when nothing lies within max_range.
  std::vector<HitClass> labels;
  // Per pixel, the noise-free optical-z depth of that first hit, m (0 where kNothing).
  std::vector<float> true_depth_m;
};

class DepthCamera {
 public:
  // Builds the spatial index over the scene's solids once (copies what it needs: the scene
  // may go away).
  DepthCamera(const Scene& scene, DepthCameraOptions options);

  // Renders the view with the chair's base at world_T_base (floor level). `dynamic` are the
  // moving cylinders (people), labelled with their own hit_class (kPerson for people). Every
  // random draw is a function of (seed, sequence, pixel): same inputs, same bytes.
  SimCameraFrame Render(const nav::Pose2& world_T_base, const std::vector<SolidCylinder>& dynamic,
                        nav::Time stamp, std::uint64_t seed, std::uint64_t sequence) const;

  // First hit along the world ray origin + s dir (dir is normalised here), s <= max_distance,
  // m. Pure geometry: no noise, no material effects (glass is hit). The origin must lie above
  // the floor.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double max_distance,
                                const std::vector<SolidCylinder>& dynamic) const;

  // The camera's optical frame in the world for a base pose: back-projects pixels.
  Eigen::Isometry3d WorldTCamera(const nav::Pose2& world_T_base) const;

  const DepthCameraOptions& options() const { return options_; }
  const RayCaster& caster() const { return caster_; }

 private:
  DepthCameraOptions options_;
  RayCaster caster_;
  Eigen::Isometry3d base_T_camera_;
  // Per-column x' = (u - cx) / fx and per-row y' = (v - cy) / fy: the camera-frame ray of
  // pixel (u, v) is (x', y', 1), so a ray's parameter is the optical depth of its hit.
  std::vector<double> ray_x_;
  std::vector<double> ray_y_;
  double max_ray_norm_ = 1;  // largest |(x', y', 1)| over the image
};

}  // namespace autochair::hw::sim
