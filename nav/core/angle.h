#pragma once

#include <cmath>
#include <numbers>

namespace autochair::nav {

// Wraps an angle into (-pi, pi].
inline double NormalizeAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

constexpr double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace autochair::nav
