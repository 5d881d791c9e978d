#pragma once

#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "nav/planning/cost_model.h"
#include "nav/planning/global_planner_options.h"
#include "nav/planning/grid_search.h"
#include "nav/planning/path.h"

namespace autochair::nav::planning {

// Status codes of a failed plan (PlanResult::status.code()).
inline constexpr char kStartOutsideMap[] = "start_outside_map";
inline constexpr char kGoalOutsideMap[] = "goal_outside_map";
inline constexpr char kStartOccupied[] = "start_occupied";  // the chair collides at the start
inline constexpr char kGoalOccupied[] = "goal_occupied";    // ... or at the goal pose
inline constexpr char kNoPath[] = "no_path";                // nothing connects them
inline constexpr char kTimeout[] = "timeout";               // timeout_ms or max_expansions ran out

// How a plan went, beyond its path.
struct PlanStats {
  int expansions = 0;          // cells the search expanded
  int coarse_expansions = 0;   // blocks its heuristic expanded
  int flood_expansions = 0;    // cells its backward flood from the goal expanded
  double search_cost = 0.0;    // the search path's cost (length × cost multipliers), m
  double search_length = 0.0;  // the search path's length before smoothing, m
  // Which path was returned: 2 smoothed, 1 shortcut only (smoothing collided), 0 the raw
  // search path (no smoothing asked, or both collided).
  int smoothing_level = 0;
};

struct PlanResult {
  Status status;  // ok, or one of the codes above with a message
  Path path;      // empty unless ok
  PlanStats stats;
  bool ok() const { return status.ok(); }
};

// The global planner: cost-aware A* on the global costmap, then line-of-sight shortcuts, a
// gradient smoother and headings along the path. The chair's centre never enters an inscribed,
// lethal (or, unless allowed, unknown) cell, and wherever a cell is within the chair's reach of
// an obstacle the whole rectangle is checked against lethal cells at the pose's heading; every
// returned pose passes that check (CostModel::PoseFree). Not thread-safe: it keeps its search
// buffers between calls (one planner per thread).
class GlobalPlanner {
 public:
  // The costmaps given to Plan must be inflated with `profile` (for `footprint`): the planner
  // trusts their costs to skip footprint checks far from obstacles.
  GlobalPlanner(const GlobalPlannerOptions& options, const costmap::Footprint& footprint,
                const costmap::InflationProfile& profile);

  // Plans from `start` to `goal` (map frame) on `map`. The path's first pose is `start`, its
  // last `goal`, each with its own yaw (the chair turns in place there).
  PlanResult Plan(const costmap::Costmap& map, const Pose2& start, const Pose2& goal);

  const GlobalPlannerOptions& options() const { return options_; }

 private:
  GlobalPlannerOptions options_;
  CostModel model_;
  GridSearch search_;
};

}  // namespace autochair::nav::planning
