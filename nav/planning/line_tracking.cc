#include "nav/planning/line_tracking.h"

#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::planning {

LineError ErrorToLine(const Pose2& pose, const Eigen::Vector2d& line_point, double line_yaw) {
  const Eigen::Vector2d d = pose.translation() - line_point;
  LineError e;
  e.lateral_m = -std::sin(line_yaw) * d.x() + std::cos(line_yaw) * d.y();
  e.heading = NormalizeAngle(pose.yaw() - line_yaw);
  return e;
}

double LineTrackingYawRate(const LineError& error, double speed, double distance_constant_m,
                           double heading_gain) {
  const double l = distance_constant_m;
  return -speed * (error.lateral_m / (l * l) + 2.0 * std::sin(error.heading) / l) -
         heading_gain * error.heading;
}

}  // namespace autochair::nav::planning
