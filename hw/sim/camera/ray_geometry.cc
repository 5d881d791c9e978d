#include "hw/sim/camera/ray_geometry.h"

#include <algorithm>
#include <cmath>

namespace autochair::hw::sim {

Primitive Primitive::FromBox(const SolidBox& box) {
  Primitive p;
  p.kind = Kind::kBox;
  p.material = box.material;
  p.hit_class = box.hit_class;
  p.surface_id = box.surface_id;
  p.cx = box.center.x();
  p.cy = box.center.y();
  p.cos_yaw = std::cos(box.yaw);
  p.sin_yaw = std::sin(box.yaw);
  p.hx = box.half_size.x();
  p.hy = box.half_size.y();
  p.z0 = box.z_bottom;
  p.z1 = box.z_top;
  return p;
}

Primitive Primitive::FromCylinder(const SolidCylinder& cylinder) {
  Primitive p;
  p.kind = Kind::kCylinder;
  p.material = cylinder.material;
  p.hit_class = cylinder.hit_class;
  p.surface_id = cylinder.surface_id;
  p.cx = cylinder.center.x();
  p.cy = cylinder.center.y();
  p.hx = cylinder.radius;
  p.hy = cylinder.radius;
  p.z0 = cylinder.z_bottom;
  p.z1 = cylinder.z_top;
  return p;
}

Eigen::Vector2d Primitive::FootprintMin() const {
  if (kind == Kind::kCylinder) return {cx - hx, cy - hx};
  const double ex = std::abs(cos_yaw) * hx + std::abs(sin_yaw) * hy;
  const double ey = std::abs(sin_yaw) * hx + std::abs(cos_yaw) * hy;
  return {cx - ex, cy - ey};
}

Eigen::Vector2d Primitive::FootprintMax() const {
  if (kind == Kind::kCylinder) return {cx + hx, cy + hx};
  const double ex = std::abs(cos_yaw) * hx + std::abs(sin_yaw) * hy;
  const double ey = std::abs(sin_yaw) * hx + std::abs(cos_yaw) * hy;
  return {cx + ex, cy + ey};
}

Eigen::Vector3d Primitive::BoundCorner(int k) const {
  const double sx = (k & 1) ? 1.0 : -1.0;
  const double sy = (k & 2) ? 1.0 : -1.0;
  const double z = (k & 4) ? z1 : z0;
  if (kind == Kind::kCylinder) return {cx + sx * hx, cy + sy * hx, z};
  const double lx = sx * hx;
  const double ly = sy * hy;
  return {cx + cos_yaw * lx - sin_yaw * ly, cy + sin_yaw * lx + cos_yaw * ly, z};
}

Eigen::Vector3d FaceNormal(const Primitive& p, int face, const Eigen::Vector3d& point) {
  if (p.kind == Primitive::Kind::kCylinder) {
    if (face == kCylinderTop) return Eigen::Vector3d::UnitZ();
    if (face == kCylinderBottom) return -Eigen::Vector3d::UnitZ();
    Eigen::Vector3d n(point.x() - p.cx, point.y() - p.cy, 0.0);
    const double norm = n.norm();
    return norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::UnitX();
  }
  switch (face) {
    case 0:
      return {-p.cos_yaw, -p.sin_yaw, 0.0};
    case 1:
      return {p.cos_yaw, p.sin_yaw, 0.0};
    case 2:
      return {p.sin_yaw, -p.cos_yaw, 0.0};
    case 3:
      return {-p.sin_yaw, p.cos_yaw, 0.0};
    case kBoxFaceBottom:
      return -Eigen::Vector3d::UnitZ();
    default:
      return Eigen::Vector3d::UnitZ();
  }
}

std::vector<PreparedHole> PrepareHoles(const std::vector<FloorHole>& holes) {
  std::vector<PreparedHole> out;
  for (const FloorHole& h : holes) {
    if (h.polygon.size() < 3 || h.depth <= 0) continue;  // nothing to fall into
    PreparedHole p;
    p.polygon = h.polygon;
    p.depth = h.depth;
    p.min = p.max = h.polygon.front();
    for (const Eigen::Vector2d& v : h.polygon) {
      p.min = p.min.cwiseMin(v);
      p.max = p.max.cwiseMax(v);
    }
    out.push_back(std::move(p));
  }
  return out;
}

bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > y) != (b.y() > y)) {
      const double xc = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x < xc) inside = !inside;
    }
  }
  return inside;
}

bool LeavePolygon(const PreparedHole& hole, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double t_enter, double* t_leave, int* edge) {
  // Solve o + t d = a + s (b - a) in xy for each edge; the smallest t beyond t_enter wins.
  double best = 1e300;
  int best_edge = -1;
  const std::size_t n = hole.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = hole.polygon[i];
    const Eigen::Vector2d& b = hole.polygon[(i + 1) % n];
    const double ex = b.x() - a.x();
    const double ey = b.y() - a.y();
    const double den = d.x() * ey - d.y() * ex;  // cross(d, e)
    if (std::abs(den) < 1e-18) continue;         // parallel: never crossed
    const double wx = a.x() - o.x();
    const double wy = a.y() - o.y();
    const double t = (wx * ey - wy * ex) / den;
    const double s = (wx * d.y() - wy * d.x()) / den;
    if (t > t_enter && t < best && s >= 0 && s <= 1) {
      best = t;
      best_edge = static_cast<int>(i);
    }
  }
  if (best_edge < 0) return false;
  *t_leave = best;
  *edge = best_edge;
  return true;
}

Eigen::Vector3d HoleSideNormal(const PreparedHole& hole, int edge, const Eigen::Vector3d& d) {
  const Eigen::Vector2d& a = hole.polygon[edge];
  const Eigen::Vector2d& b = hole.polygon[(edge + 1) % hole.polygon.size()];
  Eigen::Vector2d n(-(b.y() - a.y()), b.x() - a.x());
  n.normalize();
  if (n.x() * d.x() + n.y() * d.y() > 0) n = -n;
  return {n.x(), n.y(), 0.0};
}

bool IntersectFloor(const std::vector<PreparedHole>& holes, const Eigen::Vector3d& o,
                    const Eigen::Vector3d& d, double t_min, double t_max, FloorHit* hit) {
  if (d.z() >= 0 || o.z() <= 0) return false;
  const double t0 = -o.z() / d.z();
  if (t0 >= t_max) return false;
  const double x = o.x() + t0 * d.x();
  const double y = o.y() + t0 * d.y();
  for (std::size_t k = 0; k < holes.size(); ++k) {
    const PreparedHole& h = holes[k];
    if (x < h.min.x() || x > h.max.x() || y < h.min.y() || y > h.max.y()) continue;
    if (!InsidePolygon(h.polygon, x, y)) continue;
    // Below z = 0 now: the lower floor, unless the ray leaves the polygon through its side
    // first.
    const double t_low = (-h.depth - o.z()) / d.z();
    double t_side = 0;
    int edge = -1;
    if (LeavePolygon(h, o, d, t0, &t_side, &edge) && t_side < t_low) {
      if (t_side <= t_min || t_side >= t_max) return false;
      *hit = {t_side, FloorHit::Part::kHoleSide, static_cast<int>(k), edge};
      return true;
    }
    if (t_low <= t_min || t_low >= t_max) return false;
    *hit = {t_low, FloorHit::Part::kLowerFloor, static_cast<int>(k), -1};
    return true;
  }
  if (t0 <= t_min) return false;
  *hit = {t0, FloorHit::Part::kFloor, -1, -1};
  return true;
}

}  // namespace autochair::hw::sim
