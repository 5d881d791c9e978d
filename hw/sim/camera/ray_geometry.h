#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "hw/sim/scene.h"

namespace autochair::hw::sim {

// Ray intersection with the solids of a Scene. Rays are o + t d with any non-zero d (the camera
// passes d = R (x', y', 1) so that t is the optical depth); every function reports the entering
// hit only, so a ray that starts inside a solid does not see that solid.

// One box or cylinder as the ray caster stores it: flat, no strings, 8-byte fields.
struct Primitive {
  enum class Kind : std::uint8_t { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Material material = Material::kPaint;
  HitClass hit_class = HitClass::kBox;
  int surface_id = 0;
  int index = -1;                   // position among the caster's primitives (then the dynamic)
  double cx = 0, cy = 0;            // footprint centre, m
  double cos_yaw = 1, sin_yaw = 0;  // box orientation
  double hx = 0, hy = 0;            // box half sizes along its own axes; cylinder: hx = radius
  double z0 = 0, z1 = 0;            // bottom and top, m

  static Primitive FromBox(const SolidBox& box);
  static Primitive FromCylinder(const SolidCylinder& cylinder);

  // Axis-aligned footprint bounds, m.
  Eigen::Vector2d FootprintMin() const;
  Eigen::Vector2d FootprintMax() const;
  // Corner k (0..7) of a box that encloses the solid: the box itself, or a cylinder's
  // axis-aligned bounding box.
  Eigen::Vector3d BoundCorner(int k) const;
};

// Faces reported by the intersections. Box: 0 -x, 1 +x, 2 -y, 3 +y (own axes), 4 bottom,
// 5 top. Cylinder: 0 side, 1 bottom, 2 top.
constexpr int kBoxFaceBottom = 4;
constexpr int kBoxFaceTop = 5;
constexpr int kCylinderSide = 0;
constexpr int kCylinderBottom = 1;
constexpr int kCylinderTop = 2;

// The ray origin in the primitive's own frame (box axes, or relative to a cylinder's axis).
// The camera computes it once per frame and primitive, since all its rays share one origin.
struct LocalOrigin {
  double x = 0, y = 0, z = 0;
};

inline LocalOrigin ToLocal(const Primitive& p, const Eigen::Vector3d& o) {
  const double dx = o.x() - p.cx;
  const double dy = o.y() - p.cy;
  if (p.kind == Primitive::Kind::kCylinder) return {dx, dy, o.z()};
  return {p.cos_yaw * dx + p.sin_yaw * dy, -p.sin_yaw * dx + p.cos_yaw * dy, o.z()};
}

namespace ray_detail {

// Narrows [t_near, t_far] by the slab lo <= o + t d <= hi; records which face is entered.
inline bool Slab(double o, double d, double lo, double hi, int face_lo, double& t_near,
                 double& t_far, int& face) {
  if (std::abs(d) < 1e-12) return o >= lo && o <= hi;
  const double inv = 1.0 / d;
  double ta = (lo - o) * inv;
  double tb = (hi - o) * inv;
  int entered = face_lo;
  if (ta > tb) {
    std::swap(ta, tb);
    entered = face_lo + 1;
  }
  if (ta > t_near) {
    t_near = ta;
    face = entered;
  }
  if (tb < t_far) t_far = tb;
  return t_near <= t_far;
}

}  // namespace ray_detail

// Entering hit with t in (t_min, t_max): writes t and the face and returns true.
// `ol` = ToLocal(p, o); `d` is the world direction.
inline bool IntersectLocal(const Primitive& p, const LocalOrigin& ol, const Eigen::Vector3d& d,
                           double t_min, double t_max, double* t, int* face) {
  if (p.kind == Primitive::Kind::kBox) {
    const double dlx = p.cos_yaw * d.x() + p.sin_yaw * d.y();
    const double dly = -p.sin_yaw * d.x() + p.cos_yaw * d.y();
    double t_near = -1e300;
    double t_far = 1e300;
    int f = -1;
    if (!ray_detail::Slab(ol.x, dlx, -p.hx, p.hx, 0, t_near, t_far, f)) return false;
    if (!ray_detail::Slab(ol.y, dly, -p.hy, p.hy, 2, t_near, t_far, f)) return false;
    if (!ray_detail::Slab(ol.z, d.z(), p.z0, p.z1, 4, t_near, t_far, f)) return false;
    // f < 0: a zero direction. t_near <= t_min: the box is behind or holds the origin.
    if (f < 0 || t_near <= t_min || t_near >= t_max) return false;
    *t = t_near;
    *face = f;
    return true;
  }
  // Cylinder: the side from the smaller root of |o + t d|^2 = r^2 in xy, the caps as planes.
  const double r2 = p.hx * p.hx;
  double best = t_max;
  int best_face = -1;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = ol.x * ol.x + ol.y * ol.y - r2;
  if (a > 1e-24 && c > 0) {  // c <= 0: inside the infinite cylinder, no entering side hit
    const double b = ol.x * d.x() + ol.y * d.y();
    const double disc = b * b - a * c;
    if (disc >= 0 && b < 0) {
      const double ts = (-b - std::sqrt(disc)) / a;
      const double z = ol.z + ts * d.z();
      if (ts > t_min && ts < best && z >= p.z0 && z <= p.z1) {
        best = ts;
        best_face = kCylinderSide;
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    const bool from_above = ol.z > p.z1 && d.z() < 0;
    const bool from_below = ol.z < p.z0 && d.z() > 0;
    if (from_above || from_below) {
      const double zc = from_above ? p.z1 : p.z0;
      const double tc = (zc - ol.z) / d.z();
      if (tc > t_min && tc < best) {
        const double x = ol.x + tc * d.x();
        const double y = ol.y + tc * d.y();
        if (x * x + y * y <= r2) {
          best = tc;
          best_face = from_above ? kCylinderTop : kCylinderBottom;
        }
      }
    }
  }
  if (best_face < 0) return false;
  *t = best;
  *face = best_face;
  return true;
}

inline bool Intersect(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      double t_min, double t_max, double* t, int* face) {
  return IntersectLocal(p, ToLocal(p, o), d, t_min, t_max, t, face);
}

// Outward unit normal of a face at world point `point`.
Eigen::Vector3d FaceNormal(const Primitive& p, int face, const Eigen::Vector3d& point);

// A floor hole with its bounds, ready for point-in-polygon tests.
struct PreparedHole {
  std::vector<Eigen::Vector2d> polygon;
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  double depth = 0;  // m below z = 0
};

std::vector<PreparedHole> PrepareHoles(const std::vector<FloorHole>& holes);

// Even-odd point-in-polygon.
bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y);

// What a ray meets of the floor: the plane z = 0, or, inside a hole, the lower floor
// z = -depth or the hole's vertical side where the ray leaves the polygon first.
struct FloorHit {
  enum class Part : std::uint8_t { kFloor, kLowerFloor, kHoleSide };
  double t = 0;
  Part part = Part::kFloor;
  int hole = -1;  // index into the holes (lower floor and side)
  int edge = -1;  // side: polygon edge from vertex edge to edge + 1
};

// The floor hit of o + t d with t in (t_min, t_max), if any. The origin must be above z = 0.
bool IntersectFloor(const std::vector<PreparedHole>& holes, const Eigen::Vector3d& o,
                    const Eigen::Vector3d& d, double t_min, double t_max, FloorHit* hit);

// Inside an InsidePolygon-accepting hole: the first t > t_enter where the xy projection of
// the ray crosses an edge of the polygon (the ray leaves it), and that edge.
bool LeavePolygon(const PreparedHole& hole, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double t_enter, double* t_leave, int* edge);

// Unit normal of a hole's side wall at `edge` as a ray with direction d sees it from inside the
// hole: horizontal, facing back against the ray.
Eigen::Vector3d HoleSideNormal(const PreparedHole& hole, int edge, const Eigen::Vector3d& d);

}  // namespace autochair::hw::sim
