#pragma once

#include <Eigen/Core>
#include <array>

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
