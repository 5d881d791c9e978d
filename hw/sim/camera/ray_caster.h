#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "hw/sim/camera/primitive_grid.h"
#include "hw/sim/camera/ray_geometry.h"
#include "hw/sim/scene.h"

namespace autochair::hw::sim {

// What a ray hit, as small as the inner loop can afford (24 bytes, copied per pixel);
// Describe() fills in the rest.
struct RawHit {
  double t = std::numeric_limits<double>::infinity();  // ray parameter (units of |d|)
  const Primitive* primitive = nullptr;                // null: the floor (see part)
  std::int32_t face = 0;   // primitive face (ray_geometry.h); hole side: the polygon edge
  std::int16_t hole = -1;  // lower floor and hole side: which hole
  FloorHit::Part part = FloorHit::Part::kFloor;  // when primitive is null
  bool valid = false;

  // A primitive's hit (the floor fields keep what they were: SameSurface may then split a run
  // of one face where it crosses a hole's floor, which costs a run, not a byte).
  void SetPrimitive(double hit_t, const Primitive* p, std::int32_t hit_face) {
    t = hit_t;
    primitive = p;
    face = hit_face;
    valid = true;
  }

  void SetFloor(const FloorHit& f) {
    t = f.t;
    primitive = nullptr;
    face = f.edge;
    hole = static_cast<std::int16_t>(f.hole);
    part = f.part;
    valid = true;
  }
};

// A hit with everything shading and ground truth need.
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // world, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, unit, facing the ray's side
  HitClass hit_class = HitClass::kNothing;
  Material material = Material::kPaint;
  int surface_id = 0;
  int face = 0;                                  // to give each face its own texture
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // coordinates in the surface, m
};

// Surface ids of the floor, which the Scene does not number: the floor is -1, the lower floor
// of hole k is -2 - 2k and its side -3 - 2k.
constexpr int kFloorSurfaceId = -1;
inline int LowerFloorSurfaceId(int hole) { return -2 - 2 * hole; }
inline int HoleSideSurfaceId(int hole) { return -3 - 2 * hole; }

// An angle-like coordinate around a circle for textures: within 0.004 rad of atan2(y, x),
// continuous, several times cheaper (cylinder pixels are many: legs, chairs, people).
inline double PseudoAngle(double x, double y) {
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  if (ax == 0 && ay == 0) return 0;
  // atan on [0, 1] as r (pi/4 + 0.273 (1 - r)), then unfolded to the octant.
  const bool steep = ay > ax;
  const double r = steep ? ax / ay : ay / ax;
  double a = r * (0.7853981633974483 + 0.273 * (1 - r));
  if (steep) a = 1.5707963267948966 - a;
  if (x < 0) a = 3.141592653589793 - a;
  return y < 0 ? -a : a;
}

// The static geometry of a Scene with its spatial index, built once; casts world rays.
class RayCaster {
 public:
  // `cell_size`: grid cell side, m.
  explicit RayCaster(const Scene& scene, double cell_size = 0.5);

  // First entering hit of o + t d with t in (t_min, t_max) among the static solids, the floor
  // and `dynamic` (tested brute force). d need not be unit.
  RawHit Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
              std::span<const Primitive> dynamic) const;

  SurfacePoint Describe(const RawHit& hit, const Eigen::Vector3d& o,
                        const Eigen::Vector3d& d) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const PrimitiveGrid& grid() const { return grid_; }
  const std::vector<PreparedHole>& holes() const { return holes_; }
  Material floor_material() const { return floor_material_; }

 private:
  std::vector<Primitive> primitives_;  // the scene's boxes, then its cylinders
  PrimitiveGrid grid_;
  std::vector<PreparedHole> holes_;
  Material floor_material_ = Material::kPaint;
};

// The floor part of a cast: fills `hit` when the floor is met before hit->t.
inline void CastFloor(const std::vector<PreparedHole>& holes, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d, double t_min, RawHit* hit) {
  FloorHit f;
  if (IntersectFloor(holes, o, d, t_min, hit->t, &f)) hit->SetFloor(f);
}

}  // namespace autochair::hw::sim
