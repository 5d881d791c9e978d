#include "nav/planning/path_smoothing.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::planning {
namespace {

// Longest shortcut tried, m: longer straight runs gain nothing from one segment, and each
// candidate is checked sample by sample.
constexpr double kMaxShortcutLength = 5.0;
// Candidates tried past the last acceptable one before giving up on this anchor: a segment
// that clips a corner can fail while a longer one, past the corner's shadow, succeeds.
constexpr int kMaxMisses = 8;
// The smoother stops early once no point moves more than this in a pass, m.
constexpr double kSettled = 1e-5;

}  // namespace

Polyline ShortcutPath(const Polyline& points, const std::vector<double>& cost,
                      const CostModel& model, double tolerance) {
  if (points.size() <= 2) return points;
  Polyline out{points.front()};
  std::vector<std::size_t> candidates;
  std::size_t i = 0;
  const std::size_t n = points.size();
  while (i + 1 < n) {
    candidates.clear();
    int misses = 0;
    for (std::size_t j = i + 2; j < n && misses < kMaxMisses; ++j) {
      if ((points[j] - points[i]).norm() > kMaxShortcutLength) break;
      const auto c = model.SegmentCost(points[i], points[j], false);
      if (c && *c <= (1.0 + tolerance) * (cost[j] - cost[i]) + 1e-9) {
        candidates.push_back(j);
        misses = 0;
      } else {
        ++misses;
      }
    }
    // The cheap pass ignored the rectangle: confirm the furthest candidate with it, falling
    // back through shorter ones (halving the list) to the plain next step.
    std::size_t next = i + 1;
    while (!candidates.empty()) {
      const std::size_t j = candidates.back();
      if (model.SegmentCost(points[i], points[j], true)) {
        next = j;
        break;
      }
      candidates.resize(candidates.size() / 2);
    }
    out.push_back(points[next]);
    i = next;
  }
  return out;
}

Polyline Resample(const Polyline& polyline, double spacing) {
  if (polyline.size() < 2) return polyline;
  Polyline out{polyline.front()};
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector2d d = polyline[i] - polyline[i - 1];
    const int m = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing - 1e-9)));
    for (int k = 1; k < m; ++k) out.push_back(polyline[i - 1] + d * (static_cast<double>(k) / m));
    out.push_back(polyline[i]);
  }
  return out;
}

Polyline SmoothPolyline(const Polyline& points, int iterations, double smooth_weight,
                        double data_weight, const std::vector<bool>& pinned,
                        const CostModel* model) {
  Polyline p = points;
  if (p.size() < 3) return p;
  // The cost under each point, kept as it moves (one lookup per step instead of two).
  std::vector<costmap::Cost> cost;
  if (model) {
    cost.reserve(p.size());
    for (const Eigen::Vector2d& q : p) cost.push_back(model->CostAt(q));
  }
  for (int it = 0; it < iterations; ++it) {
    double moved = 0.0;  // the largest step of this pass, m²
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      if (!pinned.empty() && pinned[i]) continue;
      const Eigen::Vector2d next = p[i] + data_weight * (points[i] - p[i]) +
                                   smooth_weight * (p[i - 1] + p[i + 1] - 2 * p[i]);
      if (model) {
        const costmap::Cost to = model->CostAt(next);
        if (model->Multiplier(to) == CostModel::kBlocked) continue;
        if (model->NeedsFootprintCheck(to) && to > cost[i]) continue;
        cost[i] = to;
      }
      moved = std::max(moved, (next - p[i]).squaredNorm());
      p[i] = next;
    }
    if (moved < kSettled * kSettled) break;  // converged: further passes change nothing visible
  }
  return p;
}

std::vector<Pose2> PosesAlong(const Polyline& points, double start_yaw, double goal_yaw) {
  std::vector<Pose2> poses;
  poses.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    double yaw;
    if (i == 0) {
      yaw = start_yaw;
    } else if (i + 1 == points.size()) {
      yaw = goal_yaw;
    } else {
      const Eigen::Vector2d d = points[i + 1] - points[i - 1];
      yaw = d.squaredNorm() > 0 ? std::atan2(d.y(), d.x()) : poses.back().yaw();
    }
    poses.emplace_back(points[i].x(), points[i].y(), yaw);
  }
  return poses;
}

std::vector<Pose2> PosesAlongSegments(const Polyline& polyline, double spacing, double start_yaw,
                                      double goal_yaw) {
  std::vector<Pose2> poses;
  if (polyline.empty()) return poses;
  poses.emplace_back(polyline.front().x(), polyline.front().y(), start_yaw);
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector2d d = polyline[i] - polyline[i - 1];
    const double yaw = std::atan2(d.y(), d.x());
    const int m = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing - 1e-9)));
    // The turn in place onto this segment, then the points along it.
    if (i > 1) poses.emplace_back(polyline[i - 1].x(), polyline[i - 1].y(), yaw);
    for (int k = 1; k < m; ++k) {
      const Eigen::Vector2d p = polyline[i - 1] + d * (static_cast<double>(k) / m);
      poses.emplace_back(p.x(), p.y(), yaw);
    }
    if (i + 1 < polyline.size()) poses.emplace_back(polyline[i].x(), polyline[i].y(), yaw);
  }
  poses.emplace_back(polyline.back().x(), polyline.back().y(), goal_yaw);
  return poses;
}

}  // namespace autochair::nav::planning
