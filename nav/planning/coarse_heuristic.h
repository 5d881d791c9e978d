#pragma once

#include <cstdint>
#include <vector>

#include "nav/planning/cost_model.h"
#include "nav/planning/search_heap.h"

namespace autochair::nav::planning {

// The fine search's heuristic: cost-to-goal on a grid of kFactor × kFactor blocks, each costing
// the mean multiplier of its traversable cells and passable when it has one, found by an A* that
// runs from the goal's block toward the start's and is resumed on demand whenever the fine
// search asks about a block it has not settled yet. A step between neighbouring blocks is open
// only when some fine move crosses their shared border as the fine search could take it: from a
// traversable cell (or the start) onto one that is the goal or where the chair fits entered by
// that move. That sees the doorways the chair's centre passes but its rectangle does not: the
// cells where it fits at no heading there form a line at least 5 cells long (they stretch a few
// cells beyond the wall's thickness), so some block border crosses the line between two of
// them. Unseen, such doorways lure the fine search into flooding whatever lies behind them. A fine
// path only takes open steps between passable blocks, so a block the coarse search cannot reach
// proves that no fine path exists from there; and the coarse cost follows the fine one closely (it
// may overestimate a little: the mean, and a block's length at the ends), so the fine search
// expands little more than the path itself.
class CoarseHeuristic {
 public:
  static constexpr int kFactor = 4;
  static constexpr float kUnreachable = CostModel::kBlocked;

  // Starts a new goal on model.map(); `start_cell` steers the search's order. The model's
  // heading cache is shared with the fine search.
  void Reset(CostModel& model, CellIndex goal_cell, CellIndex start_cell);

  // Cost-to-goal estimate for a fine cell, m-equivalent (kUnreachable when no path can exist).
  float Value(CellIndex fine) {
    const std::uint32_t b =
        static_cast<std::uint32_t>((fine.y / kFactor) * width_ + fine.x / kFactor);
    return marks_.IsClosed(b) ? g_[b] : Settle(b);
  }
  int expansions() const { return expansions_; }

 private:
  float Settle(std::uint32_t block);
  float BlockMultiplier(std::uint32_t block);
  // True when a fine move leads from block (bx, by) into its neighbour (bx + dx, by + dy).
  bool Crossable(int bx, int by, int dx, int dy);
  // The fine cell may start a crossing move / be entered by fine move m (see the class comment).
  bool MayLeave(int x, int y);
  bool MayEnter(int x, int y, int m);

  CostModel* model_ = nullptr;
  int width_ = 0, height_ = 0;
  int start_bx_ = 0, start_by_ = 0;
  std::uint32_t start_cell_ = 0, goal_cell_ = 0;  // fine cell indices
  std::vector<float> g_;
  std::vector<float> multiplier_;          // per block, valid when mult_stamp_ is current
  std::vector<std::uint32_t> mult_stamp_;  // the marks' generation it was computed in
  SearchMarks marks_;
  SearchHeap heap_;
  int expansions_ = 0;
};

}  // namespace autochair::nav::planning
