#include "nav/costmap/costmap.h"

#include <cassert>
#include <cmath>

namespace autochair::nav::costmap {

Costmap::Costmap(Eigen::Vector2d origin, double resolution, int width, int height, Cost fill)
    : origin_(origin), resolution_(resolution), width_(width), height_(height) {
  assert(resolution > 0 && width >= 0 && height >= 0);
  costs_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CellIndex Costmap::WorldToCellUnchecked(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
          static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
}

std::optional<CellIndex> Costmap::WorldToCell(const Eigen::Vector2d& p) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return std::nullopt;
  const double cx = (p.x() - origin_.x()) / resolution_;
  const double cy = (p.y() - origin_.y()) / resolution_;
  if (cx < 0 || cy < 0 || cx >= width_ || cy >= height_) return std::nullopt;
  return CellIndex{static_cast<int>(cx), static_cast<int>(cy)};
}

Eigen::Vector2d Costmap::CellCenter(CellIndex c) const {
  return origin_ + resolution_ * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
}

bool Costmap::SameGeometry(const Costmap& other) const {
  return origin_ == other.origin_ && resolution_ == other.resolution_ && width_ == other.width_ &&
         height_ == other.height_;
}

Cost CostFromOccupancy(std::int8_t occupancy, int occupied_threshold) {
  if (occupancy < 0) return kNoInformation;
  return occupancy >= occupied_threshold ? kLethalCost : kFreeCost;
}

Costmap CostmapFromGrid(const Grid& grid, int occupied_threshold) {
  Costmap map(grid.origin(), grid.resolution(), grid.width(), grid.height());
  for (std::size_t i = 0; i < grid.cells().size(); ++i) {
    map.costs()[i] = CostFromOccupancy(grid.cells()[i], occupied_threshold);
  }
  return map;
}

}  // namespace autochair::nav::costmap
