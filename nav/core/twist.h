#pragma once

namespace autochair::nav {

// A velocity command or measurement of the base frame.
struct Twist {
  double linear = 0.0;   // forward speed, m/s (negative = reverse)
  double angular = 0.0;  // yaw rate, rad/s (positive = counter-clockwise)

  bool IsZero() const { return linear == 0.0 && angular == 0.0; }
  friend bool operator==(const Twist&, const Twist&) = default;
};

}  // namespace autochair::nav
