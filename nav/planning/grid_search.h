#pragma once

#include <cstdint>
#include <vector>

#include "nav/planning/coarse_heuristic.h"
#include "nav/planning/cost_model.h"
#include "nav/planning/global_planner_options.h"
#include "nav/planning/search_heap.h"

namespace autochair::nav::planning {

enum class SearchOutcome { kFound, kNoPath, kTimeout };

// Cost-aware A* over the 8-connected costmap grid: flat per-cell arrays reused between searches
// (a generation stamp instead of clearing them), a binary heap with lazy deletion, and the
// CoarseHeuristic's cost-to-goal (at least the octile distance) times heuristic_weight.
// Stepping onto a cell costs the step length times the cell's CostModel multiplier and needs an
// EntryHeading at which the chair fits, except on the goal cell, whose pose the caller checks at
// the goal's own heading.
// Once the search has expanded options.flood_after_expansions cells, a breadth-first flood runs
// backward from the goal over the same moves, two cells per fine expansion, until it touches a
// cell the search has reached: when the goal lies in a pocket the rectangle cannot enter and
// the coarse heuristic did not see it, the flood runs dry within the pocket's size and proves
// `kNoPath`, where the search alone would expand everything reachable from the start first.
class GridSearch {
 public:
  struct Result {
    SearchOutcome outcome = SearchOutcome::kNoPath;
    std::vector<std::uint32_t> cells;    // start to goal, cell indices
    std::vector<double> cost;            // cumulative cost at each of `cells`, m-equivalent
    std::vector<std::uint8_t> headings;  // CostModel heading class the chair fits at, per cell
    int expansions = 0;                  // fine cells expanded
    int coarse_expansions = 0;           // blocks the heuristic's search expanded
    int flood_expansions = 0;            // cells the backward flood expanded
  };

  // Searches from `start` to `goal` (cell indices of model.map(), both in the map).
  Result Search(CostModel& model, std::uint32_t start, std::uint32_t goal,
                const GlobalPlannerOptions& options);

 private:
  std::vector<float> g_;
  std::vector<std::uint8_t> move_;     // the move that reached each cell
  std::vector<std::uint8_t> heading_;  // the heading class it was reached at
  SearchMarks marks_;
  SearchHeap heap_;
  SearchMarks flood_marks_;           // cells the backward flood has reached
  std::vector<std::uint32_t> flood_;  // its FIFO queue
  CoarseHeuristic coarse_;
};

}  // namespace autochair::nav::planning
