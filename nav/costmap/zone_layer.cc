#include "nav/costmap/zone_layer.h"

#include <algorithm>
#include <cmath>

#include "nav/costmap/raytrace.h"

namespace autochair::nav::costmap {
namespace {

Bounds BoxOf(const Zone& zone) {
  Bounds b;
  for (const Eigen::Vector2d& p : zone.polygon) b.Expand(p);
  return b;
}

// Fills the cells of `window` whose centres lie inside the polygon (even-odd), calling
// paint(cell) for each: one sorted list of edge crossings per row.
template <class Paint>
void ScanFill(const Costmap& map, const CellWindow& window,
              const std::vector<Eigen::Vector2d>& polygon, Paint&& paint) {
  const std::size_t n = polygon.size();
  if (n < 3) return;
  std::vector<double> xs;
  for (int y = window.y0; y < window.y1; ++y) {
    const double cy = map.origin().y() + (y + 0.5) * map.resolution();
    xs.clear();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[j];
      if ((a.y() > cy) == (b.y() > cy)) continue;  // half-open: each vertex counted once
      xs.push_back(a.x() + (cy - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells whose centre x lies in [xs[k], xs[k+1]).
      const double first = std::ceil((xs[k] - map.origin().x()) / map.resolution() - 0.5);
      const double last = std::ceil((xs[k + 1] - map.origin().x()) / map.resolution() - 0.5) - 1;
      const int x0 = static_cast<int>(std::max<double>(first, window.x0));
      const int x1 = static_cast<int>(std::min<double>(last, window.x1 - 1));
      for (int x = x0; x <= x1; ++x) paint(CellIndex{x, y});
    }
  }
}

}  // namespace

bool PolygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return n >= 3 && inside;
}

void ZoneLayer::SetZones(std::vector<Zone> zones) {
  for (const Zone& z : zones_) changed_.Expand(BoxOf(z));
  zones_ = std::move(zones);
  for (const Zone& z : zones_) changed_.Expand(BoxOf(z));
}

std::optional<double> ZoneLayer::SpeedLimitAt(const Eigen::Vector2d& p) const {
  std::optional<double> limit;
  for (const Zone& z : zones_) {
    if (!PolygonContains(z.polygon, p)) continue;
    const double cap = z.kind == Zone::Kind::kKeepOut ? 0.0 : std::max(0.0, z.speed_limit);
    limit = limit ? std::min(*limit, cap) : cap;
  }
  return limit;
}

Cost ZoneLayer::SlowZoneCost(double speed_limit) const {
  const double slowdown = 1.0 - std::clamp(speed_limit / options_.reference_speed, 0.0, 1.0);
  const long cost = std::lround(options_.max_slow_cost * slowdown);
  return static_cast<Cost>(std::clamp(cost, 1L, static_cast<long>(kMaxGradedCost)));
}

void ZoneLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  // The box's cells include the vertices' cells, so every cell an edge crosses too.
  bounds.Expand(changed_);
  changed_ = Bounds();
}

void ZoneLayer::UpdateCosts(Costmap& master, const CellWindow& window) {
  for (const Zone& zone : zones_) {
    if (zone.kind == Zone::Kind::kSlow) {
      const Cost cost = SlowZoneCost(zone.speed_limit);
      ScanFill(master, window, zone.polygon, [&](CellIndex c) {
        Cost& m = master.at(c);
        if (m != kNoInformation) m = std::max(m, cost);
      });
      continue;
    }
    ScanFill(master, window, zone.polygon, [&](CellIndex c) { master.at(c) = kLethalCost; });
    const std::size_t n = zone.polygon.size();
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
      const CellIndex a = master.WorldToCellUnchecked(zone.polygon[i]);
      const CellIndex b = master.WorldToCellUnchecked(zone.polygon[(i + 1) % n]);
      ForEachCellOnLine(a, b, [&](CellIndex c) {
        if (window.Contains(c)) master.at(c) = kLethalCost;
        return true;
      });
    }
  }
}

}  // namespace autochair::nav::costmap
