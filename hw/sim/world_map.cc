#include "hw/sim/world_map.h"

#include <algorithm>
#include <cmath>

#include "hw/sim/collision.h"
#include "hw/sim/scene.h"

namespace autochair::hw::sim {
namespace {

struct Bounds {
  Eigen::Vector2d lo{1e300, 1e300};
  Eigen::Vector2d hi{-1e300, -1e300};
  void Add(const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Add(const Eigen::Vector2d& c, double r) {
    Add(c - Eigen::Vector2d(r, r));
    Add(c + Eigen::Vector2d(r, r));
  }
};

bool InBand(double z_bottom, double z_top, const nav::ChairModel& chair) {
  return z_top > kGroundClearance && z_bottom < chair.height;
}

// Calls f(cell) for the grid cells overlapping the axis-aligned box [lo, hi].
template <class F>
void ForCellsIn(const nav::Grid& grid, const Bounds& b, F&& f) {
  const nav::CellIndex c0 = grid.WorldToCellUnchecked(b.lo);
  const nav::CellIndex c1 = grid.WorldToCellUnchecked(b.hi);
  for (int y = std::max(0, c0.y); y <= std::min(grid.height() - 1, c1.y); ++y) {
    for (int x = std::max(0, c0.x); x <= std::min(grid.width() - 1, c1.x); ++x) f({x, y});
  }
}

}  // namespace

nav::Grid WorldOccupancyGrid(const World& world, const nav::ChairModel& chair, double resolution_m,
                             double margin_m) {
  const Scene scene = BuildScene(world);
  Bounds all;
  for (const SolidBox& b : scene.boxes) all.Add(b.center, b.half_size.norm());
  for (const SolidCylinder& c : scene.cylinders) all.Add(c.center, c.radius);
  for (const FloorHole& h : scene.holes) {
    for (const auto& p : h.polygon) all.Add(p);
  }
  for (const NamedPose& s : world.starts) all.Add(s.pose.translation());
  if (all.lo.x() > all.hi.x()) all.Add(Eigen::Vector2d::Zero());
  const Eigen::Vector2d origin = all.lo - Eigen::Vector2d(margin_m, margin_m);
  const Eigen::Vector2d size = all.hi - all.lo + Eigen::Vector2d(2 * margin_m, 2 * margin_m);
  nav::Grid grid(origin, resolution_m, static_cast<int>(std::ceil(size.x() / resolution_m)),
                 static_cast<int>(std::ceil(size.y() / resolution_m)), nav::kCellFree);

  const double half = resolution_m / 2;
  const OrientedRect unit_cell{Eigen::Vector2d::Zero(), Eigen::Vector2d(half, half), 0.0};
  for (const SolidBox& b : scene.boxes) {
    if (!InBand(b.z_bottom, b.z_top, chair)) continue;
    const OrientedRect rect{b.center, b.half_size, b.yaw};
    Bounds bb;
    bb.Add(b.center, b.half_size.norm());
    ForCellsIn(grid, bb, [&](nav::CellIndex c) {
      OrientedRect cell = unit_cell;
      cell.center = grid.CellCenter(c);
      if (RectsOverlap(rect, cell)) grid.at(c) = nav::kCellOccupied;
    });
  }
  for (const SolidCylinder& cyl : scene.cylinders) {
    if (!InBand(cyl.z_bottom, cyl.z_top, chair)) continue;
    Bounds bb;
    bb.Add(cyl.center, cyl.radius);
    ForCellsIn(grid, bb, [&](nav::CellIndex c) {
      OrientedRect cell = unit_cell;
      cell.center = grid.CellCenter(c);
      if (RectCircleDistance(cell, cyl.center, cyl.radius) <= 0.0) grid.at(c) = nav::kCellOccupied;
    });
  }
  for (const FloorHole& hole : scene.holes) {
    Bounds bb;
    for (const auto& p : hole.polygon) bb.Add(p);
    ForCellsIn(grid, bb, [&](nav::CellIndex c) {
      if (PointInPolygon(grid.CellCenter(c), hole.polygon)) grid.at(c) = nav::kCellOccupied;
    });
  }
  return grid;
}

}  // namespace autochair::hw::sim
