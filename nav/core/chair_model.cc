#include "nav/core/chair_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autochair::nav {

double ChairModel::InscribedRadius() const {
  const double front = footprint_center_x + length / 2;
  const double back = length / 2 - footprint_center_x;
  return std::max(0.0, std::min({front, back, width / 2}));
}

double ChairModel::CircumscribedRadius() const {
  const double along = std::abs(footprint_center_x) + length / 2;
  return std::hypot(along, width / 2);
}

double ChairModel::metres_per_tick() const {
  return 2.0 * std::numbers::pi * wheel_radius / ticks_per_turn;
}

}  // namespace autochair::nav
