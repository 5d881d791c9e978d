#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hw/sim/camera/ray_geometry.h"

namespace autochair::hw::sim {

// A uniform 2D grid over the primitives' footprints (every solid is a vertical extrusion, so
// xy is where the scene is sparse). Each cell lists the primitives whose footprint overlaps it
// exactly (a separating-axis test for rotated boxes, so a long diagonal wall costs the cells it
// crosses, not its bounding square). Rays walk it cell by cell along their xy projection
// (Amanatides-Woo DDA); a query returns the primitives near a region.
class PrimitiveGrid {
 public:
  PrimitiveGrid() = default;
  // `cell_size` in m; grown when the grid would exceed `max_cells`.
  PrimitiveGrid(const std::vector<Primitive>& primitives, double cell_size,
                std::size_t max_cells = 4'000'000);

  bool empty() const { return nx_ == 0; }
  double cell_size() const { return cell_; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  std::size_t entries() const { return items_.size(); }

  // Calls visit(const int* begin, const int* end, double t_exit) for each cell the ray
  // o + t d (t in [t0, t1]) crosses in xy, nearest first; t_exit is where the ray leaves the
  // cell (clamped to t1). Stops when visit returns false. A primitive can appear in several
  // cells, and a hit found in one cell may lie in a later one: the caller keeps walking until
  // its best hit is closer than t_exit.
  template <class Visit>
  void Walk(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
            Visit&& visit) const;

  // Appends the index of every primitive whose footprint may overlap the rectangle [lo, hi],
  // each once. `seen` is scratch of at least the primitive count, all zero on entry and exit.
  void Query(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, std::vector<int>* out,
             std::vector<std::uint8_t>* seen) const;

 private:
  const int* CellBegin(int ix, int iy) const { return items_.data() + begin_[Index(ix, iy)]; }
  const int* CellEnd(int ix, int iy) const { return items_.data() + begin_[Index(ix, iy) + 1]; }
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ix);
  }

  double cell_ = 1.0;
  double inv_cell_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // corner of cell (0, 0)
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint32_t> begin_;  // nx*ny + 1 offsets into items_ (compressed rows)
  std::vector<int> items_;
};

template <class Visit>
void PrimitiveGrid::Walk(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
                         Visit&& visit) const {
  if (nx_ == 0) return;
  // Clip the parameter range to the grid's rectangle.
  const double lo[2] = {origin_.x(), origin_.y()};
  const double hi[2] = {origin_.x() + nx_ * cell_, origin_.y() + ny_ * cell_};
  const double od[2] = {o.x(), o.y()};
  const double dd[2] = {d.x(), d.y()};
  for (int a = 0; a < 2; ++a) {
    if (std::abs(dd[a]) < 1e-15) {
      if (od[a] < lo[a] || od[a] > hi[a]) return;
      continue;
    }
    double ta = (lo[a] - od[a]) / dd[a];
    double tb = (hi[a] - od[a]) / dd[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;

  const double px = o.x() + t0 * d.x();
  const double py = o.y() + t0 * d.y();
  int ix = std::clamp(static_cast<int>(std::floor((px - origin_.x()) * inv_cell_)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((py - origin_.y()) * inv_cell_)), 0, ny_ - 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int step_x = 0;
  int step_y = 0;
  double t_next_x = kInf;
  double t_next_y = kInf;
  double dt_x = kInf;
  double dt_y = kInf;
  if (d.x() > 1e-15) {
    step_x = 1;
    t_next_x = (origin_.x() + (ix + 1) * cell_ - o.x()) / d.x();
    dt_x = cell_ / d.x();
  } else if (d.x() < -1e-15) {
    step_x = -1;
    t_next_x = (origin_.x() + ix * cell_ - o.x()) / d.x();
    dt_x = -cell_ / d.x();
  }
  if (d.y() > 1e-15) {
    step_y = 1;
    t_next_y = (origin_.y() + (iy + 1) * cell_ - o.y()) / d.y();
    dt_y = cell_ / d.y();
  } else if (d.y() < -1e-15) {
    step_y = -1;
    t_next_y = (origin_.y() + iy * cell_ - o.y()) / d.y();
    dt_y = -cell_ / d.y();
  }
  while (true) {
    const double t_exit = std::min(std::min(t_next_x, t_next_y), t1);
    if (!visit(CellBegin(ix, iy), CellEnd(ix, iy), t_exit)) return;
    if (t_exit >= t1) return;
    if (t_next_x < t_next_y) {
      ix += step_x;
      if (ix < 0 || ix >= nx_) return;
      t_next_x += dt_x;
    } else {
      iy += step_y;
      if (iy < 0 || iy >= ny_) return;
      t_next_y += dt_y;
    }
  }
}

}  // namespace autochair::hw::sim
