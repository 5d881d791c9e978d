#include "nav/planning/coarse_heuristic.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autochair::nav::planning {
void CoarseHeuristic::Reset(CostModel& model, CellIndex goal_cell, CellIndex start_cell) {
  model_ = &model;
  const costmap::Costmap& map = model.map();
  start_cell_ = static_cast<std::uint32_t>(map.Index(start_cell));
  goal_cell_ = static_cast<std::uint32_t>(map.Index(goal_cell));
  const int w = (map.width() + kFactor - 1) / kFactor, h = (map.height() + kFactor - 1) / kFactor;
  const std::size_t blocks = static_cast<std::size_t>(w) * h;
  width_ = w;
  height_ = h;
  if (marks_.Begin(blocks)) {
    g_.assign(blocks, 0.0f);
    multiplier_.assign(blocks, 0.0f);
    mult_stamp_.assign(blocks, 0);
  }
  expansions_ = 0;
  heap_.clear();
  start_bx_ = start_cell.x / kFactor;
  start_by_ = start_cell.y / kFactor;
  const std::uint32_t goal =
      static_cast<std::uint32_t>((goal_cell.y / kFactor) * w + goal_cell.x / kFactor);
  g_[goal] = 0.0f;
  marks_.Open(goal);
  heap_.Push(0.0f, 0.0f, goal);
}

float CoarseHeuristic::BlockMultiplier(std::uint32_t block) {
  if (mult_stamp_[block] == marks_.generation()) return multiplier_[block];
  const costmap::Costmap& map = model_->map();
  const int bx = static_cast<int>(block % width_), by = static_cast<int>(block / width_);
  const int x1 = std::min((bx + 1) * kFactor, map.width());
  const int y1 = std::min((by + 1) * kFactor, map.height());
  float sum = 0;
  int n = 0;
  for (int y = by * kFactor; y < y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * map.width();
    for (int x = bx * kFactor; x < x1; ++x) {
      const float m = model_->MultiplierAt(row + x);
      if (m == CostModel::kBlocked) continue;
      sum += m;
      ++n;
    }
  }
  const float best = n > 0 ? sum / n : CostModel::kBlocked;
  multiplier_[block] = best;
  mult_stamp_[block] = marks_.generation();
  return best;
}

bool CoarseHeuristic::MayLeave(int x, int y) {
  const std::uint32_t i = static_cast<std::uint32_t>(y * model_->map().width() + x);
  return i == start_cell_ || model_->MultiplierAt(i) != CostModel::kBlocked;
}

bool CoarseHeuristic::MayEnter(int x, int y, int m) {
  const std::uint32_t i = static_cast<std::uint32_t>(y * model_->map().width() + x);
  if (model_->MultiplierAt(i) == CostModel::kBlocked) return false;
  return i == goal_cell_ || model_->EntryHeading(i, m) >= 0;
}

bool CoarseHeuristic::Crossable(int bx, int by, int dx, int dy) {
  const costmap::Costmap& map = model_->map();
  // The fine move with direction (mx, my), as an index into kMoveDx/kMoveDy.
  const auto move = [](int mx, int my) {
    for (int m = 0; m < 8; ++m) {
      if (kMoveDx[m] == mx && kMoveDy[m] == my) return m;
    }
    return 0;
  };
  // Border cells: x (or y) of the leaving block's column (row) next to the neighbour.
  const int ex = dx > 0 ? bx * kFactor + kFactor - 1 : bx * kFactor;
  const int ey = dy > 0 ? by * kFactor + kFactor - 1 : by * kFactor;
  if (dx != 0 && dy != 0) {  // diagonal: only the corner cells touch
    return MayLeave(ex, ey) && MayEnter(ex + dx, ey + dy, move(dx, dy));
  }
  // Along the shared border: every cell of the leaving side and the up-to-three cells it touches
  // on the other side. Cheap pairs (no footprint check on either) are tried first.
  const bool vertical = dx != 0;  // the border is a column
  const int lo = vertical ? by * kFactor : bx * kFactor;
  const int hi = std::min(lo + kFactor, vertical ? map.height() : map.width());
  for (int pass = 0; pass < 2; ++pass) {
    for (int t = lo; t < hi; ++t) {
      const int ax = vertical ? ex : t, ay = vertical ? t : ey;
      for (int s = -1; s <= 1; ++s) {
        const int u = t + s;
        if (u < lo || u >= hi) continue;
        const int cx = vertical ? ex + dx : u, cy = vertical ? u : ey + dy;
        if (pass == 0 && (model_->NeedsFootprintCheck(map.at({ax, ay})) ||
                          model_->NeedsFootprintCheck(map.at({cx, cy})))) {
          continue;
        }
        if (MayLeave(ax, ay) && MayEnter(cx, cy, move(cx - ax, cy - ay))) return true;
      }
    }
  }
  return false;
}

float CoarseHeuristic::Settle(std::uint32_t block) {
  const float step = static_cast<float>(kFactor * model_->map().resolution());
  const float diag = step * std::numbers::sqrt2_v<float>;
  // Octile distance to the start's block: consistent, as every multiplier is at least 1.
  const auto h = [&](int x, int y) {
    const int dx = std::abs(x - start_bx_), dy = std::abs(y - start_by_);
    return step * static_cast<float>(std::max(dx, dy) - std::min(dx, dy)) +
           diag * static_cast<float>(std::min(dx, dy));
  };
  while (!heap_.empty()) {
    const SearchNode top = heap_.Pop();
    if (marks_.IsClosed(top.index) || top.g > g_[top.index]) continue;
    marks_.Close(top.index);
    ++expansions_;
    const int x = static_cast<int>(top.index % width_), y = static_cast<int>(top.index / width_);
    for (int m = 0; m < 8; ++m) {
      const int nx = x + kMoveDx[m], ny = y + kMoveDy[m];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::uint32_t n = static_cast<std::uint32_t>(ny * width_ + nx);
      if (marks_.IsClosed(n)) continue;
      const float mult = BlockMultiplier(n);
      if (mult == CostModel::kBlocked) continue;
      const float g = top.g + (m % 2 ? diag : step) * mult;
      if (marks_.IsOpen(n) && g >= g_[n]) continue;
      // The fine path runs the other way: from the neighbour into this block.
      if (!Crossable(nx, ny, -kMoveDx[m], -kMoveDy[m])) continue;
      g_[n] = g;
      marks_.Open(n);
      heap_.Push(g + h(nx, ny), g, n);
    }
    if (top.index == block) return top.g;
  }
  // Exhausted: nothing more is reachable from the goal.
  marks_.Close(block);
  g_[block] = kUnreachable;
  return kUnreachable;
}

}  // namespace autochair::nav::planning
