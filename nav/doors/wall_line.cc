#include "nav/doors/wall_line.h"

#include <Eigen/Dense>
#include <cmath>

namespace autochair::nav::doors {

std::optional<WallLine> WallLineFromPlane(const Eigen::Vector4f& c,
                                          const Eigen::Vector2f& viewpoint) {
  const float h = Eigen::Vector2f(c.x(), c.y()).norm();
  if (!(h > 1e-6f)) return std::nullopt;
  WallLine line{Eigen::Vector2f(c.x(), c.y()) / h, -c.w() / h};
  if (line.Across(viewpoint) < 0) {
    line.normal = -line.normal;
    line.offset = -line.offset;
  }
  return line;
}

std::optional<Eigen::Vector2f> Intersect(const WallLine& a, const WallLine& b, float min_sine) {
  Eigen::Matrix2f m;
  m.row(0) = a.normal.transpose();
  m.row(1) = b.normal.transpose();
  const float det = m.determinant();  // the sine of the angle between unit normals
  if (std::abs(det) < min_sine) return std::nullopt;
  return m.inverse() * Eigen::Vector2f(a.offset, b.offset);
}

}  // namespace autochair::nav::doors
