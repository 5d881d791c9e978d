#include "tests/nav/perception/synthetic_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "nav/core/angle.h"

namespace autochair::nav::perception::testing {
namespace {

constexpr double kFar = 50.0;  // m: "infinite" extent of floors and walls
constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab method generalised to half-spaces (Cyrus-Beck clipping): the entry point is the last
// plane the ray enters before it leaves any.
RayHit IntersectSolid(const ConvexSolid& solid, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d) {
  double t_enter = 0.0;
  double t_exit = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const HalfSpace& face : solid.faces) {
    const double denom = face.normal.dot(d);
    const double dist = face.offset - face.normal.dot(o);
    if (std::abs(denom) < 1e-15) {
      if (dist < 0.0) return {};
      continue;
    }
    const double t = dist / denom;
    if (denom < 0.0) {
      if (t > t_enter) {
        t_enter = t;
        normal = face.normal;
      }
    } else {
      t_exit = std::min(t_exit, t);
    }
    if (t_enter > t_exit) return {};
  }
  if (normal.isZero()) return {};  // origin inside: not a surface seen from outside
  return RayHit{true, t_enter, normal, solid.label};
}

RayHit IntersectCylinder(const VerticalCylinder& c, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d) {
  RayHit best;
  const Eigen::Vector2d oc = o.head<2>() - c.centre;
  const Eigen::Vector2d dxy = d.head<2>();
  const double a = dxy.squaredNorm();
  if (a > 1e-15) {
    const double b = 2.0 * oc.dot(dxy);
    const double cc = oc.squaredNorm() - c.radius * c.radius;
    const double disc = b * b - 4.0 * a * cc;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      const double z = o.z() + t * d.z();
      if (t > 0.0 && z >= c.z_min && z <= c.z_max) {
        const Eigen::Vector2d n = (oc + t * dxy) / c.radius;
        best = RayHit{true, t, Eigen::Vector3d(n.x(), n.y(), 0.0), c.label};
      }
    }
  }
  if (d.z() < 0.0 && o.z() > c.z_max) {  // the flat top
    const double t = (c.z_max - o.z()) / d.z();
    const Eigen::Vector2d p = oc + t * dxy;
    if (p.squaredNorm() <= c.radius * c.radius && (!best.hit || t < best.t)) {
      best = RayHit{true, t, Eigen::Vector3d::UnitZ(), c.label};
    }
  }
  return best;
}

ConvexSolid FloorSlab(double top, PointLabel label) {
  return Box(Eigen::Vector3d(-kFar, -kFar, top - 1.0), Eigen::Vector3d(kFar, kFar, top), label);
}

}  // namespace

ConvexSolid Box(const Eigen::Vector3d& min, const Eigen::Vector3d& max, PointLabel label) {
  ConvexSolid s;
  s.label = label;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    s.faces.push_back({e, max[axis]});
    s.faces.push_back({-e, -min[axis]});
  }
  return s;
}

Scene FlatFloor() { return Scene{"flat_floor", {FloorSlab(0.0, PointLabel::kGround)}, {}}; }

Scene WallAhead(double distance) {
  Scene s = FlatFloor();
  s.name = "wall";
  s.solids.push_back(Box(Eigen::Vector3d(distance, -kFar, -0.5),
                         Eigen::Vector3d(distance + 0.2, kFar, 2.5), PointLabel::kObstacle));
  return s;
}

Scene StepUp(double height, double distance) {
  Scene s = FlatFloor();
  s.name = "step_up";
  s.solids.push_back(Box(Eigen::Vector3d(distance, -kFar, -0.5),
                         Eigen::Vector3d(kFar, kFar, height), PointLabel::kObstacle));
  return s;
}

Scene StepDown(double height, double distance) {
  Scene s{"step_down", {FloorSlab(-height, PointLabel::kGround)}, {}};
  s.solids.push_back(Box(Eigen::Vector3d(-kFar, -kFar, -height - 1.0),
                         Eigen::Vector3d(distance, kFar, 0.0), PointLabel::kGround));
  return s;
}

Scene RampUp(double angle_deg, double distance, double rise) {
  Scene s = FlatFloor();
  s.name = "ramp";
  const double a = DegToRad(angle_deg);
  const double length = rise / std::tan(a);
  // Drivable when no steeper than the chair's ground threshold (20°).
  const PointLabel label = angle_deg <= 20.0 ? PointLabel::kGround : PointLabel::kObstacle;
  ConvexSolid wedge;
  wedge.label = label;
  // Under the slope: z <= (x - distance) tan a  <=>  -sin a * x + cos a * z <= -sin a * distance.
  wedge.faces.push_back({Eigen::Vector3d(-std::sin(a), 0.0, std::cos(a)), -std::sin(a) * distance});
  wedge.faces.push_back({-Eigen::Vector3d::UnitZ(), 0.5});
  wedge.faces.push_back({Eigen::Vector3d::UnitX(), distance + length});
  wedge.faces.push_back({Eigen::Vector3d::UnitY(), kFar});
  wedge.faces.push_back({-Eigen::Vector3d::UnitY(), kFar});
  s.solids.push_back(wedge);
  s.solids.push_back(Box(Eigen::Vector3d(distance + length, -kFar, -0.5),
                         Eigen::Vector3d(kFar, kFar, rise), label));
  return s;
}

Scene TableAhead(double distance, double top_height, double leg_diameter) {
  Scene s = FlatFloor();
  s.name = "table";
  const double depth = 0.8;
  const double half_width = 0.6;
  const double thickness = 0.03;
  s.solids.push_back(Box(Eigen::Vector3d(distance, -half_width, top_height - thickness),
                         Eigen::Vector3d(distance + depth, half_width, top_height),
                         PointLabel::kObstacle));
  const double r = 0.5 * leg_diameter;
  for (double x : {distance + r, distance + depth - r}) {
    for (double y : {-half_width + r, half_width - r}) {
      s.cylinders.push_back(
          {Eigen::Vector2d(x, y), r, 0.0, top_height - thickness, PointLabel::kObstacle});
    }
  }
  return s;
}

Scene PoleAt(double x, double y, double diameter, double height) {
  Scene s = FlatFloor();
  s.name = "pole";
  s.cylinders.push_back(
      {Eigen::Vector2d(x, y), 0.5 * diameter, 0.0, height, PointLabel::kObstacle});
  return s;
}

Scene HoleAhead(double near_x, double far_x, double half_width, double depth) {
  Scene s{"hole", {FloorSlab(-depth, PointLabel::kGround)}, {}};
  const double bottom = -depth - 1.0;
  // The upper floor around the hole, as four slabs.
  s.solids.push_back(Box(Eigen::Vector3d(-kFar, -kFar, bottom), Eigen::Vector3d(near_x, kFar, 0.0),
                         PointLabel::kGround));
  s.solids.push_back(Box(Eigen::Vector3d(far_x, -kFar, bottom), Eigen::Vector3d(kFar, kFar, 0.0),
                         PointLabel::kGround));
  s.solids.push_back(Box(Eigen::Vector3d(near_x, half_width, bottom),
                         Eigen::Vector3d(far_x, kFar, 0.0), PointLabel::kGround));
  s.solids.push_back(Box(Eigen::Vector3d(near_x, -kFar, bottom),
                         Eigen::Vector3d(far_x, -half_width, 0.0), PointLabel::kGround));
  return s;
}

RayHit CastRay(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  RayHit best;
  auto consider = [&](const RayHit& h) {
    if (h.hit && (!best.hit || h.t < best.t)) best = h;
  };
  for (const ConvexSolid& solid : scene.solids) consider(IntersectSolid(solid, origin, dir));
  for (const VerticalCylinder& c : scene.cylinders) consider(IntersectCylinder(c, origin, dir));
  return best;
}

RenderedFrame Render(const Scene& scene, const RenderOptions& options) {
  const CameraIntrinsics& k = options.intrinsics;
  const int n = k.width * k.height;
  RenderedFrame out;
  out.frame.stamp = options.stamp;
  out.frame.sequence = options.sequence;
  out.frame.intrinsics = k;
  out.frame.depth_mm.assign(n, 0);
  out.hit.assign(n, 0);
  out.truth.assign(n, PointLabel::kIgnored);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.truth_point.assign(n, Eigen::Vector3f(nan, nan, nan));
  out.truth_depth.assign(n, 0.0f);
  const Eigen::Isometry3d base_T_camera = options.mount.base_T_camera();
  const Eigen::Vector3d origin = base_T_camera.translation();
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const int i = v * k.width + u;
      // Unit optical z, so the hit distance is the depth the camera reports.
      const Eigen::Vector3d dir =
          base_T_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const RayHit hit = CastRay(scene, origin, dir);
      if (!hit.hit || hit.t > options.sensor_max_depth) continue;
      const Eigen::Vector3d p = origin + hit.t * dir;
      PointLabel label = hit.label;
      if (p.z() > options.max_obstacle_height) {
        label = PointLabel::kIgnored;
      } else if (label == PointLabel::kGround && p.z() < -options.max_step_down) {
        label = PointLabel::kDropOff;
      }
      if (label == PointLabel::kDropOff && dir.z() < 0.0) {
        const double crossing = -origin.z() / dir.z();
        Eigen::Vector3d edge = origin + crossing * dir;
        edge.z() = 0.0;
        out.truth_dropoff_edges.push_back(edge.cast<float>());
      }
      double depth = hit.t;
      if (options.noise) {
        const double d = depth - 0.4;
        depth += (0.0012 + 0.0019 * d * d) * unit(rng);
      }
      const double mm = std::round(depth * 1000.0);
      if (mm < 1.0 || mm > 65535.0) continue;
      out.frame.depth_mm[i] = static_cast<std::uint16_t>(mm);
      out.hit[i] = 1;
      out.truth[i] = label;
      out.truth_point[i] = p.cast<float>();
      out.truth_depth[i] = static_cast<float>(hit.t);
    }
  }
  return out;
}

double ObstacleRangeAlong(const Scene& scene, double angle, double z_low, double z_high,
                          double max_range) {
  const Eigen::Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
  double best = kInf;
  for (double z = z_low; z <= z_high + 1e-9; z += 0.05) {
    const RayHit hit = CastRay(scene, Eigen::Vector3d(0.0, 0.0, z), dir);
    if (hit.hit && hit.label != PointLabel::kGround && hit.t <= max_range) {
      best = std::min(best, hit.t);
    }
  }
  return best;
}

}  // namespace autochair::nav::perception::testing
