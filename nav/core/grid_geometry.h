#pragma once

#include <Eigen/Core>
#include <cassert>
#include <cstddef>
#include <optional>

namespace autochair::nav {

// Integer coordinates of a cell: x along the columns, y along the rows.
struct CellIndex {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

// Where the cells of a 2D grid lie in the map frame, shared by every grid of the stack
// (occupancy, costs, distances): cell (0, 0) has its lower-left corner at `origin`; x grows to
// the right, y grows upward (row 0 is the bottom row, as in ROS, unlike images); cells are
// stored row by row from the bottom.
class GridGeometry {
 public:
  GridGeometry() = default;
  // Debug builds abort on a non-positive resolution or negative size.
  GridGeometry(Eigen::Vector2d origin, double resolution, int width, int height);

  const Eigen::Vector2d& origin() const { return origin_; }
  double resolution() const { return resolution_; }  // metres per cell
  int width() const { return width_; }               // cells
  int height() const { return height_; }             // cells
  double width_m() const { return width_ * resolution_; }
  double height_m() const { return height_ * resolution_; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }

  bool Contains(CellIndex c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  // The cell containing a world point (map frame, metres), or nullopt outside the grid (or for
  // a non-finite point).
  std::optional<CellIndex> WorldToCell(const Eigen::Vector2d& p) const;
  // The cell containing p even when outside the grid (may be negative or past the edge);
  // p must be finite and within about 1e8 cells of the origin.
  CellIndex WorldToCellUnchecked(const Eigen::Vector2d& p) const;
  // The world position of a cell's centre.
  Eigen::Vector2d CellCenter(CellIndex c) const {
    return origin_ + resolution_ * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
  }
  // Row-major storage index of a cell inside the grid.
  std::size_t Index(CellIndex c) const {
    assert(Contains(c));
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  CellIndex IndexToCell(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }

  // Same origin, resolution and size.
  bool SameGeometry(const GridGeometry& other) const { return *this == other; }

  friend bool operator==(const GridGeometry&, const GridGeometry&) = default;

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 0.05;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace autochair::nav
