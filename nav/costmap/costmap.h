#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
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

// A cost grid in the map frame with the same cell convention as nav::Grid: cell (0, 0) has its
// lower-left corner at `origin`, x along columns, y along rows (row 0 at the bottom).
class Costmap {
 public:
  Costmap() = default;
  Costmap(Eigen::Vector2d origin, double resolution, int width, int height,
          Cost fill = kNoInformation);

  const Eigen::Vector2d& origin() const { return origin_; }
  double resolution() const { return resolution_; }  // metres per cell
  int width() const { return width_; }               // cells
  int height() const { return height_; }             // cells
  double width_m() const { return width_ * resolution_; }
  double height_m() const { return height_ * resolution_; }

  bool Contains(CellIndex c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  std::optional<CellIndex> WorldToCell(const Eigen::Vector2d& p) const;
  // The cell containing p even outside the grid; p must be finite.
  CellIndex WorldToCellUnchecked(const Eigen::Vector2d& p) const;
  Eigen::Vector2d CellCenter(CellIndex c) const;

  Cost at(CellIndex c) const { return costs_[Index(c)]; }
  Cost& at(CellIndex c) { return costs_[Index(c)]; }
  // Cells outside the map read as `outside` (unknown by default).
  Cost ValueOr(CellIndex c, Cost outside = kNoInformation) const {
    return Contains(c) ? at(c) : outside;
  }
  std::size_t Index(CellIndex c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  CellIndex IndexToCell(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }

  const std::vector<Cost>& costs() const { return costs_; }
  std::vector<Cost>& costs() { return costs_; }

  // Same origin, resolution and size.
  bool SameGeometry(const Costmap& other) const;

  friend bool operator==(const Costmap&, const Costmap&) = default;

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 0.05;
  int width_ = 0;
  int height_ = 0;
  std::vector<Cost> costs_;
};

// The cost of an occupancy value: unknown (-1) → kNoInformation, ≥ occupied_threshold → lethal,
// otherwise free. Thresholds in percent, as in map_server's trinary mode.
Cost CostFromOccupancy(std::int8_t occupancy, int occupied_threshold = 65);

// A costmap with the grid's geometry and each cell's CostFromOccupancy.
Costmap CostmapFromGrid(const Grid& grid, int occupied_threshold = 65);

}  // namespace autochair::nav::costmap
