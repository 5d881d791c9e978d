#pragma once

#include <Eigen/Core>
#include <cstdlib>
#include <optional>
#include <utility>

#include "nav/core/grid.h"

namespace autochair::nav::costmap {

// Calls visit(CellIndex) for each cell of the 8-connected Bresenham line from `a` to `b`, both
// included, in order from a; stops early when visit returns false.
template <class Visit>
void ForEachCellOnLine(CellIndex a, CellIndex b, Visit&& visit) {
  const int dx = std::abs(b.x - a.x), dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  CellIndex c = a;
  while (true) {
    if (!visit(c)) return;
    if (c == b) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      c.x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      c.y += sy;
    }
  }
}

// The part of segment a→b inside the box [lo, hi] (Liang-Barsky), or nullopt when it misses.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ClipSegment(const Eigen::Vector2d& a,
                                                                       const Eigen::Vector2d& b,
                                                                       const Eigen::Vector2d& lo,
                                                                       const Eigen::Vector2d& hi);

}  // namespace autochair::nav::costmap
