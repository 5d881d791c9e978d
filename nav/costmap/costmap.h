#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/core/grid.h"

namespace autochair::nav::costmap {

// Cell costs, as in Nav2's costmap_2d: 0 free, 1..252 graded (near obstacles, slow zones),
// 253 the chair's inscribed circle touches an obstacle, 254 an obstacle, 255 unknown.
using Cost = std::uint8_t;
inline constexpr Cost kFreeCost = 0;
inline constexpr Cost kMaxGradedCost = 252;
inline constexpr Cost kInscribedCost = 253;
inline constexpr Cost kLethalCost = 254;
inline constexpr Cost kNoInformation = 255;

// True for costs the chair's centre may never occupy (inscribed, lethal).
inline bool IsInCollision(Cost c) { return c == kInscribedCost || c == kLethalCost; }

// A cost grid in the map frame (cell layout: GridGeometry, the same as nav::Grid's).
class Costmap : public GridGeometry {
 public:
  Costmap() = default;
  Costmap(Eigen::Vector2d origin, double resolution, int width, int height,
          Cost fill = kNoInformation)
      : GridGeometry(origin, resolution, width, height), costs_(cell_count(), fill) {}

  Cost at(CellIndex c) const { return costs_[Index(c)]; }
  Cost& at(CellIndex c) { return costs_[Index(c)]; }
  // Cells outside the map read as `outside` (unknown by default).
  Cost ValueOr(CellIndex c, Cost outside = kNoInformation) const {
    return Contains(c) ? at(c) : outside;
  }

  const std::vector<Cost>& costs() const { return costs_; }
  std::vector<Cost>& costs() { return costs_; }

  friend bool operator==(const Costmap&, const Costmap&) = default;

 private:
  std::vector<Cost> costs_;
};

// The cost of an occupancy value: unknown (-1) → kNoInformation, ≥ occupied_threshold → lethal,
// otherwise free. Thresholds in percent, as in map_server's trinary mode.
Cost CostFromOccupancy(std::int8_t occupancy, int occupied_threshold = 65);

// A costmap with the grid's geometry and each cell's CostFromOccupancy.
Costmap CostmapFromGrid(const Grid& grid, int occupied_threshold = 65);

}  // namespace autochair::nav::costmap
