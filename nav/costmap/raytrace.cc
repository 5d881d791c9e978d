#include "nav/costmap/raytrace.h"

namespace autochair::nav::costmap {

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ClipSegment(const Eigen::Vector2d& a,
                                                                       const Eigen::Vector2d& b,
                                                                       const Eigen::Vector2d& lo,
                                                                       const Eigen::Vector2d& hi) {
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  // Each side of the box: p * t <= q keeps the point inside.
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - lo.x(), hi.x() - a.x(), a.y() - lo.y(), hi.y() - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return std::nullopt;  // parallel and outside
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(a + t0 * d, a + t1 * d);
}

}  // namespace autochair::nav::costmap
