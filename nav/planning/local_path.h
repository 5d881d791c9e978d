#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "nav/core/pose2.h"

namespace autochair::nav::planning {

// The nearest point of a path to a query point.
struct PathPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double s = 0.0;         // arc length from the path's start, m
  double distance = 0.0;  // from the query point, m
  double yaw = 0.0;       // direction of the path there, rad
};

// A path (map-frame poses, start to goal) as a polyline with arc lengths, for the local
// controller: nearest points within an arc-length window (so a path that passes close to itself,
// an S or a U, is followed in order), points ahead, distances.
class LocalPath {
 public:
  LocalPath() = default;
  explicit LocalPath(std::vector<Pose2> poses);

  bool empty() const { return poses_.empty(); }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  const std::vector<Pose2>& poses() const { return poses_; }
  const Pose2& goal() const { return poses_.back(); }

  // The nearest point to p among the segments overlapping arc lengths [s_min, s_max].
  PathPoint Nearest(const Eigen::Vector2d& p, double s_min, double s_max) const;
  // The point at arc length s (clamped to the path) and the path's direction there.
  PathPoint At(double s) const;
  // The arc length of the first sharp turn after s_from: where the direction changes by at
  // least `angle` (rad) within `span` m (a shortcut path's corner, where a diff-drive chair
  // turns on the spot). min(s_to, length()) when there is none before s_to.
  double NextCorner(double s_from, double s_to, double angle, double span = 0.3) const;

 private:
  // The direction of segment i, or of the nearest segment with length for a repeated point; the
  // goal's yaw for a path of one point.
  double SegmentYaw(std::size_t i) const;

  std::vector<Pose2> poses_;
  std::vector<double> s_;  // arc length at each pose
};

}  // namespace autochair::nav::planning
