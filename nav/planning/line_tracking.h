#pragma once

#include <Eigen/Core>

#include "nav/core/pose2.h"

namespace autochair::nav::planning {

// Where the chair is against a straight line: left of it is positive.
struct LineError {
  double lateral_m = 0.0;  // signed distance of the chair from the line, m (left +)
  double heading = 0.0;    // chair yaw minus the line's, rad, in (-pi, pi]
};

LineError ErrorToLine(const Pose2& pose, const Eigen::Vector2d& line_point, double line_yaw);

// The yaw rate that brings a differential drive at speed `speed` (m/s, >= 0) onto a straight
// line (a Kanayama-style law): w = -v (e_y / L^2 + 2 sin(e_theta) / L) - k e_theta. Along the
// line the error then decays like a critically damped spring in distance travelled, settling
// within about 3 L (m), at any speed; the last term (k, 1/s) also turns the heading back while
// the chair creeps, against a disturbance that acts per metre (casters swinging round). The
// drive's latency is the caller's to predict away.
double LineTrackingYawRate(const LineError& error, double speed, double distance_constant_m,
                           double heading_gain);

}  // namespace autochair::nav::planning
