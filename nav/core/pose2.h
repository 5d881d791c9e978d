#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <iosfwd>

namespace autochair::nav {

// A rigid transform in the plane: the pose of a child frame in a parent frame.
// Named by the frames it maps between, e.g. `map_T_base` maps base coordinates into map.
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double yaw);  // metres, metres, radians (wrapped to (-pi, pi])

  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }

  // (a * b) first applies b, then a: parent_T_grandchild = parent_T_child * child_T_grandchild.
  Pose2 operator*(const Pose2& other) const;
  // Maps a point given in the child frame into the parent frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;
  Pose2 inverse() const;

  // The pose of `to` seen from `from`: from.inverse() * to.
  static Pose2 Between(const Pose2& from, const Pose2& to);

  friend bool operator==(const Pose2&, const Pose2&) = default;

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double yaw_ = 0.0;
};

// True when translation and rotation agree within the tolerances (metres, radians).
bool IsNear(const Pose2& a, const Pose2& b, double tolerance_m, double tolerance_rad);

std::ostream& operator<<(std::ostream& os, const Pose2& p);

// The planar pose as a 3D transform at floor level (z = 0, rotation about z only).
Eigen::Isometry3d ToIsometry3(const Pose2& p);

}  // namespace autochair::nav
