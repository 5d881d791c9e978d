#pragma once

#include <vector>

#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "nav/planning/cost_model.h"
#include "nav/planning/global_planner.h"
#include "nav/planning/lane_keeping.h"
#include "nav/planning/narrow_passage.h"
#include "nav/planning/path_smoothing.h"

namespace autochair::nav::planning {

// The route the navigator drives: the global planner's path, re-planned through every narrow
// passage it uses so the chair arrives square to the opening and centred, runs straight through
// it and on for a stretch, and kept to the lane side of the wide stretches in between. Where a
// passage leaves no room for the straight runs (a tiny vestibule), the planner's own path is
// kept there. Not thread-safe (one per thread, like GlobalPlanner).
class RoutePlanner {
 public:
  // `profile` is the one the costmaps given to Plan are inflated with.
  RoutePlanner(const GlobalPlannerOptions& planner, const LaneOptions& lane,
               const PassageOptions& passage, const costmap::Footprint& footprint,
               const costmap::InflationProfile& profile);

  // Plans start → goal on `map`. Fails exactly when GlobalPlanner::Plan(start, goal) does.
  PlanResult Plan(const costmap::Costmap& map, const Pose2& start, const Pose2& goal);

  // The passages the last successful plan was aligned through, in route order.
  const std::vector<NarrowPassage>& passages() const { return passages_; }

 private:
  // The straight runs through `passage` from `from` toward `goal`: the poses from the approach
  // start (`from` itself when the chair is already on it) to the exit, or empty when the runs do
  // not fit. `*pre_plan` says whether a search is needed from `from` to the first pose.
  // `incoming` is the direction the first plan arrives at the passage from.
  std::vector<Pose2> StraightRuns(const NarrowPassage& passage, const Pose2& from,
                                  const Pose2& goal, const Eigen::Vector2d& incoming,
                                  bool* pre_plan) const;
  // The points from the approach's start to the start of the straight run before the opening
  // (one point, or an arc into the run), and the heading at the first; empty when none fits.
  Polyline Approach(const NarrowPassage& passage, const Eigen::Vector2d& incoming,
                    double* start_yaw) const;
  // The search path's poses kept to the lane side (its ends stay put).
  std::vector<Pose2> Lane(const std::vector<Pose2>& poses, const costmap::Costmap& map) const;

  GlobalPlanner planner_;
  CostModel model_;
  LaneOptions lane_;
  PassageOptions passage_;
  costmap::Footprint footprint_;
  costmap::InflationProfile profile_;
  double spacing_;
  std::vector<NarrowPassage> passages_;
};

}  // namespace autochair::nav::planning
