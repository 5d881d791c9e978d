#include "hw/sim/collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace autochair::hw::sim {

std::array<Eigen::Vector2d, 4> Corners(const OrientedRect& r) {
  const Eigen::Vector2d ax(std::cos(r.yaw), std::sin(r.yaw));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d hx = ax * r.half_size.x(), hy = ay * r.half_size.y();
  return {r.center + hx + hy, r.center - hx + hy, r.center - hx - hy, r.center + hx - hy};
}

namespace {

// Distance from p to segment ab.
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool InHeightBand(double z_bottom, double z_top, const nav::ChairModel& chair) {
  return z_top > kGroundClearance && z_bottom < chair.height;
}

OrientedRect RectOf(const SolidBox& b) { return {b.center, b.half_size, b.yaw}; }

bool RectTouchesPolygon(const OrientedRect& r, const std::vector<Eigen::Vector2d>& poly,
                        Eigen::Vector2d* point) {
  const auto corners = Corners(r);
  for (const auto& c : corners) {
    if (PointInPolygon(c, poly)) return *point = c, true;
  }
  for (const auto& v : poly) {
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-r.yaw) * (v - r.center);
    if (std::abs(local.x()) <= r.half_size.x() && std::abs(local.y()) <= r.half_size.y()) {
      return *point = v, true;
    }
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    for (int k = 0; k < 4; ++k) {
      if (SegmentsIntersect(a, b, corners[k], corners[(k + 1) % 4])) return *point = a, true;
    }
  }
  return false;
}

}  // namespace

OrientedRect FootprintRect(const nav::Pose2& world_T_base, const nav::ChairModel& chair) {
  const Eigen::Vector2d center = world_T_base * Eigen::Vector2d(chair.footprint_center_x, 0.0);
  return {center, Eigen::Vector2d(chair.length / 2, chair.width / 2), world_T_base.yaw()};
}

bool RectsOverlap(const OrientedRect& a, const OrientedRect& b) {
  // Separating axis theorem: the four edge normals of the two rectangles.
  const auto ca = Corners(a), cb = Corners(b);
  for (double yaw : {a.yaw, a.yaw + M_PI / 2, b.yaw, b.yaw + M_PI / 2}) {
    const Eigen::Vector2d axis(std::cos(yaw), std::sin(yaw));
    double amin = std::numeric_limits<double>::infinity(), amax = -amin;
    double bmin = amin, bmax = -amin;
    for (const auto& p : ca) amin = std::min(amin, p.dot(axis)), amax = std::max(amax, p.dot(axis));
    for (const auto& p : cb) bmin = std::min(bmin, p.dot(axis)), bmax = std::max(bmax, p.dot(axis));
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

double RectCircleDistance(const OrientedRect& r, const Eigen::Vector2d& c, double radius) {
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-r.yaw) * (c - r.center);
  const Eigen::Vector2d clamped(std::clamp(local.x(), -r.half_size.x(), r.half_size.x()),
                                std::clamp(local.y(), -r.half_size.y(), r.half_size.y()));
  return std::max(0.0, (local - clamped).norm() - radius);
}

double RectRectDistance(const OrientedRect& a, const OrientedRect& b) {
  if (RectsOverlap(a, b)) return 0.0;
  // Disjoint convex polygons: the closest pair involves a vertex of one and an edge of the other.
  const auto ca = Corners(a), cb = Corners(b);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, PointSegmentDistance(ca[i], cb[j], cb[(j + 1) % 4]));
      best = std::min(best, PointSegmentDistance(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  }
  return best;
}

bool PointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

std::optional<Collision> FootprintCollision(const Scene& scene,
                                            const std::vector<SolidCylinder>& people,
                                            const nav::Pose2& world_T_base,
                                            const nav::ChairModel& chair) {
  const OrientedRect fp = FootprintRect(world_T_base, chair);
  const double reach = fp.half_size.norm();
  for (const SolidBox& b : scene.boxes) {
    if (!InHeightBand(b.z_bottom, b.z_top, chair)) continue;
    if ((b.center - fp.center).norm() > reach + b.half_size.norm()) continue;  // broad phase
    if (RectsOverlap(fp, RectOf(b))) return Collision{b.name, b.hit_class, b.center};
  }
  auto cylinders = [&](const std::vector<SolidCylinder>& list,
                       bool person) -> std::optional<Collision> {
    for (const SolidCylinder& c : list) {
      if (!InHeightBand(c.z_bottom, c.z_top, chair)) continue;
      if ((c.center - fp.center).norm() > reach + c.radius) continue;
      if (RectCircleDistance(fp, c.center, c.radius) <= 0.0) {
        return Collision{person ? "person " + c.name : c.name, c.hit_class, c.center};
      }
    }
    return std::nullopt;
  };
  if (auto c = cylinders(scene.cylinders, false)) return c;
  if (auto c = cylinders(people, true)) return c;
  for (const FloorHole& h : scene.holes) {
    Eigen::Vector2d point;
    if (RectTouchesPolygon(fp, h.polygon, &point)) {
      return Collision{"floor hole", HitClass::kHoleSide, point};
    }
  }
  return std::nullopt;
}

double FootprintClearance(const Scene& scene, const std::vector<SolidCylinder>& people,
                          const nav::Pose2& world_T_base, const nav::ChairModel& chair) {
  const OrientedRect fp = FootprintRect(world_T_base, chair);
  double best = std::numeric_limits<double>::infinity();
  for (const SolidBox& b : scene.boxes) {
    if (InHeightBand(b.z_bottom, b.z_top, chair))
      best = std::min(best, RectRectDistance(fp, RectOf(b)));
  }
  for (const auto* list : {&scene.cylinders, &people}) {
    for (const SolidCylinder& c : *list) {
      if (InHeightBand(c.z_bottom, c.z_top, chair)) {
        best = std::min(best, RectCircleDistance(fp, c.center, c.radius));
      }
    }
  }
  return best;
}

}  // namespace autochair::hw::sim
