#pragma once

#include "nav/core/pose2.h"
#include "nav/core/twist.h"

namespace autochair::nav {

// Dead-reckoned motion of the base in the odom frame (from wheel encoders).
struct Odometry {
  Pose2 odom_T_base;        // pose of base in odom
  Twist velocity;           // measured velocity of base
  double distance_m = 0.0;  // total distance travelled (absolute), m
};

}  // namespace autochair::nav
