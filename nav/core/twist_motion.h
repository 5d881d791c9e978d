#pragma once

#include <cmath>

#include "nav/core/pose2.h"
#include "nav/core/twist.h"

namespace autochair::nav {

// Where the base is after `t` seconds at a constant twist, in the frame it started in: an arc
// of radius v / w, or a straight line when w is (nearly) zero.
inline Pose2 IntegrateTwist(const Twist& twist, double t) {
  const double turn = twist.angular * t;
  if (std::abs(twist.angular) < 1e-9) return Pose2(twist.linear * t, 0.0, 0.0);
  const double radius = twist.linear / twist.angular;
  return Pose2(radius * std::sin(turn), radius * (1.0 - std::cos(turn)), turn);
}

}  // namespace autochair::nav
