#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hw/sim/scene.h"
#include "nav/core/chair_model.h"
#include "nav/core/pose2.h"

namespace autochair::hw::sim {

// Solids entirely below this height (m) do not touch the chair (a rug, a threshold strip).
inline constexpr double kGroundClearance = 0.02;

struct Collision {
  std::string what;  // the solid's name, "person <name>" or "floor hole"
  HitClass hit_class = HitClass::kNothing;
  Eigen::Vector2d point;  // a point of the overlap, world frame, m
};

// The chair footprint (ChairModel rectangle at world_T_base) against every static solid in its
// height band, the given people (dynamic cylinders) and the floor holes it would drive into.
// Returns the first overlap found, or nullopt when the footprint is clear.
std::optional<Collision> FootprintCollision(const Scene& scene,
                                            const std::vector<SolidCylinder>& people,
                                            const nav::Pose2& world_T_base,
                                            const nav::ChairModel& chair);

// Smallest distance (m) from the footprint to any solid in its height band or person;
// 0 when overlapping. For clearance metrics.
double FootprintClearance(const Scene& scene, const std::vector<SolidCylinder>& people,
                          const nav::Pose2& world_T_base, const nav::ChairModel& chair);

// Primitive tests, exposed for tests and other modules' ground truth.
// Oriented rectangle given by centre, half sizes and yaw.
struct OrientedRect {
  Eigen::Vector2d center;
  Eigen::Vector2d half_size;
  double yaw = 0.0;
};
// The rectangle's corners, counter-clockwise from front-left (+x +y).
std::array<Eigen::Vector2d, 4> Corners(const OrientedRect& r);
bool RectsOverlap(const OrientedRect& a, const OrientedRect& b);
double RectCircleDistance(const OrientedRect& r, const Eigen::Vector2d& c, double radius);
double RectRectDistance(const OrientedRect& a, const OrientedRect& b);
bool PointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);
OrientedRect FootprintRect(const nav::Pose2& world_T_base, const nav::ChairModel& chair);

}  // namespace autochair::hw::sim
