#include "nav/costmap/footprint.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::costmap {

Footprint Footprint::FromChair(const ChairModel& chair, double padding) {
  Footprint f;
  f.front = chair.footprint_center_x + chair.length / 2 + padding;
  f.back = chair.footprint_center_x - chair.length / 2 - padding;
  f.half_width = chair.width / 2 + padding;
  return f;
}

double Footprint::InscribedRadius() const {
  return std::max(0.0, std::min({front, -back, half_width}));
}

double Footprint::CircumscribedRadius() const {
  const double reach = std::max(std::abs(front), std::abs(back));
  return std::hypot(reach, half_width);
}

std::array<Eigen::Vector2d, 4> Footprint::Corners() const {
  return {Eigen::Vector2d(front, half_width), Eigen::Vector2d(back, half_width),
          Eigen::Vector2d(back, -half_width), Eigen::Vector2d(front, -half_width)};
}

Cost FootprintCost(const Costmap& map, const Pose2& map_T_base, const Footprint& footprint,
                   Cost unknown_as) {
  Cost worst = kFreeCost;
  ForEachCellUnderFootprint(
      map.origin(), map.resolution(), map_T_base, footprint, [&](CellIndex cell) {
        Cost cost = map.ValueOr(cell, kNoInformation);
        if (cost == kNoInformation) cost = unknown_as;
        worst = std::max(worst, cost);
        return !(worst == kNoInformation || (worst == kLethalCost && unknown_as <= kLethalCost));
      });
  return worst;
}

}  // namespace autochair::nav::costmap
