#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace autochair::nav {

// Cell values, as in ROS occupancy grids.
inline constexpr std::int8_t kCellUnknown = -1;
inline constexpr std::int8_t kCellFree = 0;
inline constexpr std::int8_t kCellOccupied = 100;

// Integer coordinates of a cell: x along the columns, y along the rows.
struct CellIndex {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

// A 2D occupancy grid in the map frame. Cell (0, 0) has its lower-left corner at `origin`;
// x grows to the right, y grows upward (row 0 is the bottom row, as in ROS, unlike images).
// Values are kCellUnknown, or 0..100 (probability of occupancy in percent).
class Grid {
 public:
  Grid() = default;
  // Debug builds abort on a non-positive resolution or negative size.
  Grid(Eigen::Vector2d origin, double resolution, int width, int height,
       std::int8_t fill = kCellUnknown);

  const Eigen::Vector2d& origin() const { return origin_; }
  double resolution() const { return resolution_; }  // metres per cell
  int width() const { return width_; }               // cells
  int height() const { return height_; }             // cells
  double width_m() const { return width_ * resolution_; }
  double height_m() const { return height_ * resolution_; }

  bool Contains(CellIndex c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  // The cell containing a world point (map frame, metres), or nullopt outside the grid.
  std::optional<CellIndex> WorldToCell(const Eigen::Vector2d& p) const;
  // The cell containing p even when outside the grid (may be negative or past the edge);
  // p must be finite and within about 1e8 cells of the origin.
  CellIndex WorldToCellUnchecked(const Eigen::Vector2d& p) const;
  // The world position of a cell's centre.
  Eigen::Vector2d CellCenter(CellIndex c) const;

  std::int8_t at(CellIndex c) const { return cells_[Index(c)]; }
  std::int8_t& at(CellIndex c) { return cells_[Index(c)]; }
  // Out-of-grid cells read as unknown.
  std::int8_t ValueOr(CellIndex c, std::int8_t outside = kCellUnknown) const {
    return Contains(c) ? at(c) : outside;
  }

  const std::vector<std::int8_t>& cells() const { return cells_; }
  std::vector<std::int8_t>& cells() { return cells_; }
  std::size_t Index(CellIndex c) const;

  friend bool operator==(const Grid&, const Grid&) = default;

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 0.05;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::int8_t> cells_;
};

}  // namespace autochair::nav
