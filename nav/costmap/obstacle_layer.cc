#include "nav/costmap/obstacle_layer.h"

#include <cmath>
#include <numbers>

#include "nav/costmap/raytrace.h"

namespace autochair::nav::costmap {

void ObstacleLayer::AddObservation(ObstacleObservation observation) {
  NoteStamp(observation.stamp);
  pending_.push_back(std::move(observation));
}

void ObstacleLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  std::optional<Time> newest;
  for (const ObstacleObservation& o : pending_) {
    Apply(o, bounds);
    newest = o.stamp;
  }
  pending_.clear();
  if (newest) Forget(*newest, bounds);
}

void ObstacleLayer::Forget(Time now, Bounds& bounds) {
  // Without persistence the records only serve confirmation: keep them that long.
  const bool forget = options_.mark_persistence_s > 0;
  const Time cutoff =
      now - FromSeconds(forget ? options_.mark_persistence_s : options_.confirm_window_s);
  while (!marks_.empty() && marks_.front().stamp < cutoff) {
    const MarkRecord old = marks_.front();
    marks_.pop_front();
    const auto it = newest_mark_.find(old.key);
    if (it == newest_mark_.end() || it->second.newest > old.stamp) continue;  // seen since
    const std::optional<CellIndex> c = grid_.WorldToCell(old.point);
    const bool obstacle = c && grid_.at(*c) == kLethalCost;
    if (forget && obstacle && !InView(old.point)) {
      // Out of sight is not gone: look again after another persistence.
      it->second.newest = now;
      marks_.push_back({now, old.key, old.point});
      continue;
    }
    newest_mark_.erase(it);
    if (!forget || !c) continue;
    if (obstacle) grid_.at(*c) = kNoInformation;
    bounds.Expand(old.point);
  }
}

bool ObstacleLayer::InView(const Eigen::Vector2d& p) const {
  if (view_.ranges.empty() || !(view_.angle_increment > 0)) return false;
  const Eigen::Vector2d d = p - view_origin_;
  const double bearing =
      std::remainder(std::atan2(d.y(), d.x()) - view_.angle_min, 2 * std::numbers::pi);
  // Nearest bin; bearings just outside the fan are out of view.
  const double index = std::round(
      (bearing < -0.5 * view_.angle_increment ? bearing + 2 * std::numbers::pi : bearing) /
      view_.angle_increment);
  if (!(index >= 0) || index >= static_cast<double>(view_.ranges.size())) return false;
  const float r = view_.ranges[static_cast<std::size_t>(index)];
  if (std::isnan(r)) return false;  // the camera saw nothing there: no evidence either way
  const double reach = std::isinf(r) ? view_.range_max : static_cast<double>(r);
  // Within a cell and a half of the return: the camera looked at it (nearer is cleared by the
  // ray; farther is hidden behind the return).
  return d.norm() <= reach + 1.5 * grid_.resolution();
}

void ObstacleLayer::Apply(const ObstacleObservation& o, Bounds& bounds) {
  if (!std::isfinite(o.origin.x()) || !std::isfinite(o.origin.y())) return;
  bounds.Expand(o.origin);
  view_origin_ = o.origin;
  view_ = o.scan;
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
    if (hit && options_.mark_scan_hits && r <= options_.obstacle_max_range) Mark(end, o.stamp);
  }
  for (const FreeDisc& d : o.vacated) ClearDisc(d, bounds);
  const double max_sq = options_.obstacle_max_range * options_.obstacle_max_range;
  for (const Eigen::Vector2d& p : o.points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    if ((p - o.origin).squaredNorm() > max_sq) continue;
    Mark(p, o.stamp);
    bounds.Expand(p);
  }
}

void ObstacleLayer::ClearDisc(const FreeDisc& d, Bounds& bounds) {
  if (grid_.width() == 0 || grid_.height() == 0 || !(d.radius > 0)) return;
  if (!std::isfinite(d.centre.x()) || !std::isfinite(d.centre.y())) return;
  const double r = grid_.resolution();
  const int n = static_cast<int>(std::ceil(d.radius / r));
  const CellIndex c0 = grid_.WorldToCellUnchecked(d.centre);
  for (int dy = -n; dy <= n; ++dy) {
    for (int dx = -n; dx <= n; ++dx) {
      const CellIndex c{c0.x + dx, c0.y + dy};
      if (!grid_.Contains(c) || grid_.at(c) != kLethalCost) continue;
      if ((grid_.CellCenter(c) - d.centre).norm() > d.radius) continue;
      // Free, and its sightings forgotten: a mark needs confirming afresh.
      grid_.at(c) = kFreeCost;
      newest_mark_.erase(MarkKey(grid_.CellCenter(c)));
      bounds.Expand(grid_.CellCenter(c));
    }
  }
}

std::int64_t ObstacleLayer::MarkKey(const Eigen::Vector2d& centre) const {
  // The cell keyed by its centre's integer coordinates from the map origin (32 bits each):
  // stable while the rolling grid moves by whole cells.
  const double r = grid_.resolution();
  const std::int64_t kx = static_cast<std::int64_t>(std::floor(centre.x() / r));
  const std::int64_t ky = static_cast<std::int64_t>(std::floor(centre.y() / r));
  return (kx << 32) ^ (ky & 0xffffffff);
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

void ObstacleLayer::Mark(const Eigen::Vector2d& p, Time stamp) {
  const std::optional<CellIndex> c = grid_.WorldToCell(p);
  if (!c) return;
  if (options_.mark_persistence_s <= 0 && options_.confirm_observations <= 1) {
    grid_.at(*c) = kLethalCost;
    return;
  }
  const Eigen::Vector2d centre = grid_.CellCenter(*c);
  const std::int64_t key = MarkKey(centre);
  CellSightings& seen = newest_mark_[key];
  if (seen.frames > 0 && seen.newest == stamp) return;  // this frame already counted it
  const bool recent =
      seen.frames > 0 && ToSeconds(stamp - seen.newest) <= options_.confirm_window_s;
  seen.frames = recent ? seen.frames + 1 : 1;
  seen.newest = stamp;
  if (seen.frames >= options_.confirm_observations) grid_.at(*c) = kLethalCost;
  marks_.push_back({stamp, key, centre});
}

}  // namespace autochair::nav::costmap
