#include "nav/core/pose2.h"

#include <cmath>
#include <ostream>

#include "nav/core/angle.h"

namespace autochair::nav {

Pose2::Pose2(double x, double y, double yaw) : x_(x), y_(y), yaw_(NormalizeAngle(yaw)) {}

Pose2 Pose2::operator*(const Pose2& other) const {
  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  return Pose2(x_ + c * other.x_ - s * other.y_, y_ + s * other.x_ + c * other.y_,
               yaw_ + other.yaw_);
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  return {x_ + c * p.x() - s * p.y(), y_ + s * p.x() + c * p.y()};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  return Pose2(-c * x_ - s * y_, s * x_ - c * y_, -yaw_);
}

Pose2 Pose2::Between(const Pose2& from, const Pose2& to) { return from.inverse() * to; }

bool IsNear(const Pose2& a, const Pose2& b, double tolerance_m, double tolerance_rad) {
  return std::hypot(a.x() - b.x(), a.y() - b.y()) <= tolerance_m &&
         std::abs(NormalizeAngle(a.yaw() - b.yaw())) <= tolerance_rad;
}

Eigen::Isometry3d ToIsometry3(const Pose2& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.yaw(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  return t;
}

std::ostream& operator<<(std::ostream& os, const Pose2& p) {
  return os << "(" << p.x() << ", " << p.y() << ", " << p.yaw() << ")";
}

}  // namespace autochair::nav
