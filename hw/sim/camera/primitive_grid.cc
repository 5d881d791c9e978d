#include "hw/sim/camera/primitive_grid.h"

namespace autochair::hw::sim {
namespace {

// Does the primitive's footprint overlap the square cell centred at (x, y) with half side h?
bool Overlaps(const Primitive& p, double x, double y, double h) {
  const double dx = x - p.cx;
  const double dy = y - p.cy;
  if (p.kind == Primitive::Kind::kCylinder) {
    const double qx = std::max(std::abs(dx) - h, 0.0);
    const double qy = std::max(std::abs(dy) - h, 0.0);
    return qx * qx + qy * qy <= p.hx * p.hx;
  }
  // Separating axes: the world axes are covered by the caller's bounding-box cell range, so
  // only the box's own two axes remain.
  const double c = p.cos_yaw;
  const double s = p.sin_yaw;
  const double cell_extent = h * (std::abs(c) + std::abs(s));
  if (std::abs(dx * c + dy * s) > p.hx + cell_extent) return false;
  if (std::abs(-dx * s + dy * c) > p.hy + cell_extent) return false;
  return true;
}

}  // namespace

PrimitiveGrid::PrimitiveGrid(const std::vector<Primitive>& primitives, double cell_size,
                             std::size_t max_cells) {
  if (primitives.empty()) return;
  Eigen::Vector2d lo = primitives.front().FootprintMin();
  Eigen::Vector2d hi = primitives.front().FootprintMax();
  for (const Primitive& p : primitives) {
    lo = lo.cwiseMin(p.FootprintMin());
    hi = hi.cwiseMax(p.FootprintMax());
  }
  // A margin so that footprints touching the bounds still fall strictly inside.
  lo -= Eigen::Vector2d::Constant(1e-6);
  hi += Eigen::Vector2d::Constant(1e-6);
  cell_ = std::max(cell_size, 1e-3);
  const Eigen::Vector2d extent = hi - lo;
  while (true) {
    nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() / cell_)));
    if (static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) <= max_cells) break;
    cell_ *= 1.5;
  }
  inv_cell_ = 1.0 / cell_;
  origin_ = lo;

  // Two passes over the same cell ranges: count per cell, then fill (compressed rows).
  const std::size_t n_cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> count(n_cells + 1, 0);
  const double h = 0.5 * cell_ + 1e-9;
  auto for_each_cell = [&](const Primitive& p, auto&& fn) {
    const Eigen::Vector2d pmin = p.FootprintMin();
    const Eigen::Vector2d pmax = p.FootprintMax();
    const int x0 =
        std::clamp(static_cast<int>(std::floor((pmin.x() - lo.x()) * inv_cell_)), 0, nx_ - 1);
    const int x1 =
        std::clamp(static_cast<int>(std::floor((pmax.x() - lo.x()) * inv_cell_)), 0, nx_ - 1);
    const int y0 =
        std::clamp(static_cast<int>(std::floor((pmin.y() - lo.y()) * inv_cell_)), 0, ny_ - 1);
    const int y1 =
        std::clamp(static_cast<int>(std::floor((pmax.y() - lo.y()) * inv_cell_)), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        const double x = lo.x() + (ix + 0.5) * cell_;
        const double y = lo.y() + (iy + 0.5) * cell_;
        if (Overlaps(p, x, y, h)) fn(Index(ix, iy));
      }
    }
  };
  for (const Primitive& p : primitives) {
    for_each_cell(p, [&](std::size_t cell) { ++count[cell]; });
  }
  begin_.assign(n_cells + 1, 0);
  for (std::size_t i = 0; i < n_cells; ++i) begin_[i + 1] = begin_[i] + count[i];
  items_.resize(begin_[n_cells]);
  std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    for_each_cell(primitives[i],
                  [&](std::size_t cell) { items_[fill[cell]++] = static_cast<int>(i); });
  }
}

void PrimitiveGrid::Query(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                          std::vector<int>* out, std::vector<std::uint8_t>* seen) const {
  if (nx_ == 0) return;
  const int x0 =
      std::clamp(static_cast<int>(std::floor((lo.x() - origin_.x()) * inv_cell_)), 0, nx_ - 1);
  const int x1 =
      std::clamp(static_cast<int>(std::floor((hi.x() - origin_.x()) * inv_cell_)), 0, nx_ - 1);
  const int y0 =
      std::clamp(static_cast<int>(std::floor((lo.y() - origin_.y()) * inv_cell_)), 0, ny_ - 1);
  const int y1 =
      std::clamp(static_cast<int>(std::floor((hi.y() - origin_.y()) * inv_cell_)), 0, ny_ - 1);
  const std::size_t first = out->size();
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      for (const int* it = CellBegin(ix, iy); it != CellEnd(ix, iy); ++it) {
        if (!(*seen)[*it]) {
          (*seen)[*it] = 1;
          out->push_back(*it);
        }
      }
    }
  }
  for (std::size_t i = first; i < out->size(); ++i) (*seen)[(*out)[i]] = 0;
}

}  // namespace autochair::hw::sim
