#include "nav/core/grid.h"

#include <cassert>
#include <cmath>

namespace autochair::nav {

Grid::Grid(Eigen::Vector2d origin, double resolution, int width, int height, std::int8_t fill)
    : origin_(origin), resolution_(resolution), width_(width), height_(height) {
  assert(resolution > 0.0);
  assert(width >= 0 && height >= 0);
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CellIndex Grid::WorldToCellUnchecked(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
          static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
}

std::optional<CellIndex> Grid::WorldToCell(const Eigen::Vector2d& p) const {
  // Compare in floating point first: casting a far-away coordinate to int is undefined.
  const double fx = std::floor((p.x() - origin_.x()) / resolution_);
  const double fy = std::floor((p.y() - origin_.y()) / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return std::nullopt;  // NaN too
  return CellIndex{static_cast<int>(fx), static_cast<int>(fy)};
}

Eigen::Vector2d Grid::CellCenter(CellIndex c) const {
  return origin_ + resolution_ * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
}

std::size_t Grid::Index(CellIndex c) const {
  assert(Contains(c));
  return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
         static_cast<std::size_t>(c.x);
}

}  // namespace autochair::nav
