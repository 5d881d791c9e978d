#pragma once

#include <algorithm>
#include <cmath>

namespace autochair::nav::planning {

// Moves `value` towards `target` by at most `up` (away from zero) or `down` (towards zero): one
// period of a speed under acceleration and braking limits.
inline double Ramp(double value, double target, double up, double down) {
  const bool slowing = std::abs(target) < std::abs(value) || target * value < 0;
  const double step = slowing ? down : up;
  return std::clamp(target, value - step, value + step);
}

}  // namespace autochair::nav::planning
