#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/core/grid_geometry.h"

namespace autochair::nav {

// Cell values, as in ROS occupancy grids.
inline constexpr std::int8_t kCellUnknown = -1;
inline constexpr std::int8_t kCellFree = 0;
inline constexpr std::int8_t kCellOccupied = 100;

// A 2D occupancy grid in the map frame (cell layout: GridGeometry).
// Values are kCellUnknown, or 0..100 (probability of occupancy in percent).
class Grid : public GridGeometry {
 public:
  Grid() = default;
  Grid(Eigen::Vector2d origin, double resolution, int width, int height,
       std::int8_t fill = kCellUnknown)
      : GridGeometry(origin, resolution, width, height), cells_(cell_count(), fill) {}

  std::int8_t at(CellIndex c) const { return cells_[Index(c)]; }
  std::int8_t& at(CellIndex c) { return cells_[Index(c)]; }
  // Out-of-grid cells read as unknown.
  std::int8_t ValueOr(CellIndex c, std::int8_t outside = kCellUnknown) const {
    return Contains(c) ? at(c) : outside;
  }

  const std::vector<std::int8_t>& cells() const { return cells_; }
  std::vector<std::int8_t>& cells() { return cells_; }

  friend bool operator==(const Grid&, const Grid&) = default;

 private:
  std::vector<std::int8_t> cells_;
};

}  // namespace autochair::nav
