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
  const double pad = map.resolution() / 2;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector2d& corner : footprint.Corners()) {
    const Eigen::Vector2d p = map_T_base * corner;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const CellIndex c0 = map.WorldToCellUnchecked(lo - Eigen::Vector2d(pad, pad));
  const CellIndex c1 = map.WorldToCellUnchecked(hi + Eigen::Vector2d(pad, pad));
  // Walk the bounding box in base-frame coordinates: one rotation per row, one add per cell.
  const double c = std::cos(map_T_base.yaw()), s = std::sin(map_T_base.yaw());
  const double r = map.resolution();
  Cost worst = kFreeCost;
  for (int y = c0.y; y <= c1.y; ++y) {
    const Eigen::Vector2d first = map.CellCenter({c0.x, y}) - map_T_base.translation();
    double bx = c * first.x() + s * first.y();
    double by = -s * first.x() + c * first.y();
    for (int x = c0.x; x <= c1.x; ++x, bx += c * r, by -= s * r) {
      if (!footprint.Contains({bx, by}, pad)) continue;
      Cost cost = map.ValueOr({x, y}, kNoInformation);
      if (cost == kNoInformation) cost = unknown_as;
      worst = std::max(worst, cost);
      if (worst == kNoInformation || (worst == kLethalCost && unknown_as <= kLethalCost)) {
        return worst;
      }
    }
  }
  return worst;
}

}  // namespace autochair::nav::costmap
