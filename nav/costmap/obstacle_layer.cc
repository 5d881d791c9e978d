#include "nav/costmap/obstacle_layer.h"

#include <cmath>

#include "nav/costmap/raytrace.h"

namespace autochair::nav::costmap {

void ObstacleLayer::AddObservation(ObstacleObservation observation) {
  NoteStamp(observation.stamp);
  pending_.push_back(std::move(observation));
}

void ObstacleLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  for (const ObstacleObservation& o : pending_) Apply(o, bounds);
  pending_.clear();
}

void ObstacleLayer::Apply(const ObstacleObservation& o, Bounds& bounds) {
  if (!std::isfinite(o.origin.x()) || !std::isfinite(o.origin.y())) return;
  bounds.Expand(o.origin);
  // Clear first, then mark, so this frame's obstacles survive its own rays.
  const ClearingScan& scan = o.scan;
  const double reach = std::min<double>(scan.range_max, options_.raytrace_max_range);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (std::isnan(r) || r < 0) continue;  // unknown: says nothing about free space
    const double angle = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const bool hit = std::isfinite(r);
    // A hit within reach clears up to its cell; a miss or a hit beyond reach clears to reach.
    const bool hit_within = hit && r <= reach;
    const Eigen::Vector2d end = o.origin + (hit_within ? static_cast<double>(r) : reach) * dir;
    ClearRay(o.origin, end, !hit_within);
    bounds.Expand(end);
    if (hit && options_.mark_scan_hits && r <= options_.obstacle_max_range) Mark(end);
  }
  const double max_sq = options_.obstacle_max_range * options_.obstacle_max_range;
  for (const Eigen::Vector2d& p : o.points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    if ((p - o.origin).squaredNorm() > max_sq) continue;
    Mark(p);
    bounds.Expand(p);
  }
}

void ObstacleLayer::ClearRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             bool include_end) {
  if (grid_.width() == 0 || grid_.height() == 0) return;
  // Clip to the grid, a hair inside so the end cells exist.
  const double eps = 1e-6 * grid_.resolution();
  const Eigen::Vector2d lo = grid_.origin() + Eigen::Vector2d(eps, eps);
  const Eigen::Vector2d hi =
      grid_.origin() + Eigen::Vector2d(grid_.width_m() - eps, grid_.height_m() - eps);
  const auto clipped = ClipSegment(from, to, lo, hi);
  if (!clipped) return;
  const CellIndex a = grid_.WorldToCellUnchecked(clipped->first);
  const CellIndex b = grid_.WorldToCellUnchecked(clipped->second);
  // The end cell is the hit only when the segment was not cut short by the grid's edge.
  const bool end_is_hit = !include_end && clipped->second == to;
  ForEachCellOnLine(a, b, [&](CellIndex c) {
    if (end_is_hit && c == b) return false;
    if (grid_.Contains(c)) grid_.at(c) = kFreeCost;
    return true;
  });
}

void ObstacleLayer::Mark(const Eigen::Vector2d& p) {
  if (const std::optional<CellIndex> c = grid_.WorldToCell(p)) grid_.at(*c) = kLethalCost;
}

}  // namespace autochair::nav::costmap
