#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>

#include "nav/costmap/costmap.h"

namespace autochair::nav::costmap {

// An axis-aligned box in the map frame, m, that layers grow in their bounds phase to say where
// their costs changed. Starts empty.
struct Bounds {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  // The whole plane: a layer whose every cell may have changed (a new map, new zones).
  static Bounds Everything() {
    const double inf = std::numeric_limits<double>::infinity();
    return {-inf, -inf, inf, inf};
  }
  bool empty() const { return min_x > max_x || min_y > max_y; }
  void Expand(const Eigen::Vector2d& p) {
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  void Expand(const Bounds& b) {
    min_x = std::min(min_x, b.min_x);
    min_y = std::min(min_y, b.min_y);
    max_x = std::max(max_x, b.max_x);
    max_y = std::max(max_y, b.max_y);
  }
  // Grows a non-empty box by `margin` m on every side.
  void Grow(double margin) {
    if (empty()) return;
    min_x -= margin;
    min_y -= margin;
    max_x += margin;
    max_y += margin;
  }
};

// Cells [x0, x1) × [y0, y1) of a costmap.
struct CellWindow {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  static CellWindow All(const Costmap& map) { return {0, 0, map.width(), map.height()}; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool Contains(CellIndex c) const { return c.x >= x0 && c.y >= y0 && c.x < x1 && c.y < y1; }
  friend bool operator==(const CellWindow&, const CellWindow&) = default;
};

// The cells of `map` that a box touches, clipped to the map (empty for an empty box).
CellWindow ToCellWindow(const Costmap& map, const Bounds& bounds);

}  // namespace autochair::nav::costmap
