#include "nav/planning/coarse_heuristic.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autochair::nav::planning {
void CoarseHeuristic::Reset(const CostModel& model, CellIndex goal_cell, CellIndex start_cell) {
  model_ = &model;
  const costmap::Costmap& map = model.map();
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
