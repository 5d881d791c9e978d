#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "nav/core/chair_model.h"
#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"

namespace autochair::nav::costmap {

// The chair's footprint: a rectangle in the base frame (origin at the drive axle, x forward).
// Rear-wheel-drive chairs have the rectangle ahead of the axle (front > -back).
struct Footprint {
  double front = 0.535;      // m ahead of the axle
  double back = -0.535;      // m (negative: behind the axle)
  double half_width = 0.33;  // m each side

  // The chair's rectangle grown by `padding` metres on every side.
  static Footprint FromChair(const ChairModel& chair, double padding = 0.0);

  // Largest circle about the axle inside the rectangle, m (0 if the axle is outside it).
  double InscribedRadius() const;
  // Smallest circle about the axle containing the rectangle, m.
  double CircumscribedRadius() const;
  // Corners in the base frame, counter-clockwise from front-left.
  std::array<Eigen::Vector2d, 4> Corners() const;
  // True when the base-frame point lies inside the rectangle grown by `padding` m.
  bool Contains(const Eigen::Vector2d& base_point, double padding = 0.0) const {
    return base_point.x() <= front + padding && base_point.x() >= back - padding &&
           base_point.y() <= half_width + padding && base_point.y() >= -half_width - padding;
  }
};

// Calls visit(CellIndex) for every cell of a grid (origin, resolution: lower-left corner of cell
// (0, 0), m per cell) whose centre lies within the footprint at `map_T_base` grown by half a
// cell, including cells off the grid; stops early when visit returns false. Row by row.
template <class Visit>
void ForEachCellUnderFootprint(const Eigen::Vector2d& origin, double resolution,
                               const Pose2& map_T_base, const Footprint& footprint, Visit&& visit) {
  const double pad = resolution / 2;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector2d& corner : footprint.Corners()) {
    const Eigen::Vector2d p = map_T_base * corner;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const auto cell_of = [&](double v, double o) {
    return static_cast<int>(std::floor((v - o) / resolution));
  };
  const int x0 = cell_of(lo.x() - pad, origin.x()), x1 = cell_of(hi.x() + pad, origin.x());
  const int y0 = cell_of(lo.y() - pad, origin.y()), y1 = cell_of(hi.y() + pad, origin.y());
  // Walk the bounding box in base-frame coordinates: one rotation per row, one add per cell.
  const double c = std::cos(map_T_base.yaw()), s = std::sin(map_T_base.yaw());
  const double r = resolution;
  for (int y = y0; y <= y1; ++y) {
    const Eigen::Vector2d first =
        origin + r * Eigen::Vector2d(x0 + 0.5, y + 0.5) - map_T_base.translation();
    double bx = c * first.x() + s * first.y();
    double by = -s * first.x() + c * first.y();
    for (int x = x0; x <= x1; ++x, bx += c * r, by -= s * r) {
      if (!footprint.Contains({bx, by}, pad)) continue;
      if (!visit(CellIndex{x, y})) return;
    }
  }
}

// The highest cost under the footprint at `map_T_base`, over every cell whose centre lies within
// the rectangle grown by half a cell (so a cell the outline crosses counts). Unknown cells and
// cells outside the costmap count as `unknown_as`.
Cost FootprintCost(const Costmap& map, const Pose2& map_T_base, const Footprint& footprint,
                   Cost unknown_as = kNoInformation);

// True when a cell under the footprint is lethal; with `unknown_is_lethal`, unknown and
// off-map cells are too.
inline bool FootprintInCollision(const Costmap& map, const Pose2& map_T_base,
                                 const Footprint& footprint, bool unknown_is_lethal = false) {
  return FootprintCost(map, map_T_base, footprint, unknown_is_lethal ? kLethalCost : kFreeCost) >=
         kLethalCost;
}

}  // namespace autochair::nav::costmap
