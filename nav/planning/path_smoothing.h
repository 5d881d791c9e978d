#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/planning/cost_model.h"

namespace autochair::nav::planning {

using Polyline = std::vector<Eigen::Vector2d>;

// Greedy line-of-sight shortcutting: from each kept point, the furthest later point whose
// straight segment is traversable (footprint included) and costs at most (1 + tolerance) times
// the stretch of `points` it replaces (`cost[i]` is the cumulative cost at points[i]). Keeps the
// first and last points; consecutive points of `points` must be traversable already.
Polyline ShortcutPath(const Polyline& points, const std::vector<double>& cost,
                      const CostModel& model, double tolerance);

// The polyline with points added so that none are more than `spacing` m apart (its own
// points kept, each segment split evenly).
Polyline Resample(const Polyline& polyline, double spacing);

// Gradient smoothing: each point not pinned moves toward its neighbours' midpoint
// (smooth_weight) and back toward its original place (data_weight); the ends stay put.
// `pinned` is empty or one flag per point. With a `model`, a step is refused when it would put
// the point on a blocked cell, or on a costlier cell within the chair's reach of an obstacle:
// smoothing may round corners, not move the path toward walls.
Polyline SmoothPolyline(const Polyline& points, int iterations, double smooth_weight,
                        double data_weight, const std::vector<bool>& pinned,
                        const CostModel* model = nullptr);

// Poses along the points: the first gets `start_yaw`, the last `goal_yaw`, the others the
// direction from their predecessor to their successor.
std::vector<Pose2> PosesAlong(const Polyline& points, double start_yaw, double goal_yaw);

// Poses at most `spacing` m apart along each segment of the polyline, heading along it, the
// chair turning in place at each vertex (two poses there: the incoming and the outgoing
// heading). The first gets `start_yaw`, the last `goal_yaw`.
std::vector<Pose2> PosesAlongSegments(const Polyline& polyline, double spacing, double start_yaw,
                                      double goal_yaw);

}  // namespace autochair::nav::planning
