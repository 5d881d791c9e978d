#pragma once

#include "nav/core/options.h"

namespace autochair::nav::planning {

// The global planner's settings: the search's cost model and budget, and the smoothing.
struct GlobalPlannerOptions {
  // Traversal cost of a step = its length × (1 + cost_weight · cell cost / 252): 0 plans the
  // shortest path; larger values keep further from walls at the price of longer paths.
  double cost_weight = 2.0;
  // Plan through unknown cells (as if free, at cost unknown_cost); otherwise they block.
  bool allow_unknown = false;
  int unknown_cost = 200;  // cost charged for an unknown cell when allow_unknown, 0..252
  // The search's f = g + heuristic_weight · h, h the cost-aware coarse cost-to-goal: 1 finds
  // nearly the cheapest path; a little more expands far fewer cells (cost ≤ about weight · best).
  double heuristic_weight = 1.3;
  double timeout_ms = 100.0;  // the search gives up with `timeout` after this long (0: never)
  int max_expansions = 0;     // or after expanding this many cells (0: no limit; deterministic)
  // After this many expansions a backward flood from the goal starts alongside (two cells per
  // expansion) and proves `no_path` once it runs dry: a goal in a pocket the coarse heuristic
  // did not see is then refused in about the pocket's size instead of the whole map's. Easy
  // plans finish before and pay nothing.
  int flood_after_expansions = 16384;

  // Smoothing: line-of-sight shortcuts, then a gradient smoother, then resampling.
  bool smooth = true;
  // A shortcut may replace a stretch of the search's path when its own cost is at most this
  // fraction above that stretch's cost (so shortcutting never trades clearance for length).
  double shortcut_cost_tolerance = 0.05;
  int smoothing_iterations = 60;    // gradient smoother passes
  double smooth_weight = 0.3;       // pull of each point toward its neighbours' midpoint, 0..0.5
  double data_weight = 0.1;         // pull back toward the shortcut polyline, 0..1
  double smoothing_spacing = 0.15;  // m between the points the smoother moves
  double path_spacing = 0.05;       // m between the output poses

  template <class V>
  void VisitFields(V& v) {
    v.Field("cost_weight", cost_weight,
            "step cost = length x (1 + cost_weight x cost / 252); 0 = shortest path",
            Range{0.0, 50.0});
    v.Field("allow_unknown", allow_unknown, "plan through unknown cells");
    v.Field("unknown_cost", unknown_cost, "cost of an unknown cell when allowed, 0..252",
            Range{0, 252});
    v.Field("heuristic_weight", heuristic_weight,
            "A* heuristic inflation (1 = cheapest path; more = faster, path cost <= weight x best)",
            Range{1.0, 5.0});
    v.Field("timeout_ms", timeout_ms, "search time limit, ms (0 = none)", Range{0.0, 60000.0});
    v.Field("max_expansions", max_expansions, "search expansion limit (0 = none)",
            Range{0, 100000000});
    v.Field("flood_after_expansions", flood_after_expansions,
            "expansions before a backward flood from the goal may prove no_path",
            Range{0, 100000000});
    v.Field("smooth", smooth, "shortcut and smooth the search's path");
    v.Field("shortcut_cost_tolerance", shortcut_cost_tolerance,
            "a shortcut may cost this fraction more than the stretch it replaces", Range{0.0, 1.0});
    v.Field("smoothing_iterations", smoothing_iterations, "gradient smoother passes",
            Range{0, 1000});
    v.Field("smooth_weight", smooth_weight, "smoother pull toward neighbours, 0..0.5",
            Range{0.0, 0.5});
    v.Field("data_weight", data_weight, "smoother pull toward the shortcut path, 0..1",
            Range{0.0, 1.0});
    v.Field("smoothing_spacing", smoothing_spacing, "m between smoothed points", Range{0.02, 1.0});
    v.Field("path_spacing", path_spacing, "m between output poses", Range{0.01, 1.0});
  }
};

}  // namespace autochair::nav::planning
