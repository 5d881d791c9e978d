#include "nav/core/grid_geometry.h"

#include <cassert>
#include <cmath>

namespace autochair::nav {

GridGeometry::GridGeometry(Eigen::Vector2d origin, double resolution, int width, int height)
    : origin_(origin), resolution_(resolution), width_(width), height_(height) {
  assert(resolution > 0.0);
  assert(width >= 0 && height >= 0);
}

CellIndex GridGeometry::WorldToCellUnchecked(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
          static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
}

std::optional<CellIndex> GridGeometry::WorldToCell(const Eigen::Vector2d& p) const {
  // Compare in floating point first: casting a far-away coordinate to int is undefined.
  const double fx = std::floor((p.x() - origin_.x()) / resolution_);
  const double fy = std::floor((p.y() - origin_.y()) / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return std::nullopt;  // NaN too
  return CellIndex{static_cast<int>(fx), static_cast<int>(fy)};
}

}  // namespace autochair::nav
