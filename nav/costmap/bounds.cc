#include "nav/costmap/bounds.h"

#include <cmath>

namespace autochair::nav::costmap {

CellWindow ToCellWindow(const Costmap& map, const Bounds& bounds) {
  if (bounds.empty() || map.width() == 0 || map.height() == 0) return {};
  // Clamp in cell units before converting so infinite boxes stay in int range.
  const auto cell = [&](double v, double origin, int size) {
    const double c = std::floor((v - origin) / map.resolution());
    return static_cast<int>(std::clamp(c, -1.0, static_cast<double>(size)));
  };
  CellWindow w;
  w.x0 = std::max(0, cell(bounds.min_x, map.origin().x(), map.width()));
  w.y0 = std::max(0, cell(bounds.min_y, map.origin().y(), map.height()));
  w.x1 = std::min(map.width(), cell(bounds.max_x, map.origin().x(), map.width()) + 1);
  w.y1 = std::min(map.height(), cell(bounds.max_y, map.origin().y(), map.height()) + 1);
  if (w.empty()) return {};
  return w;
}

}  // namespace autochair::nav::costmap
