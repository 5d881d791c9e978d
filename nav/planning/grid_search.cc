#include "nav/planning/grid_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace autochair::nav::planning {
GridSearch::Result GridSearch::Search(CostModel& model, std::uint32_t start, std::uint32_t goal,
                                      const GlobalPlannerOptions& options) {
  const costmap::Costmap& map = model.map();
  const std::size_t cells = map.costs().size();
  marks_.Begin(cells);
  if (g_.size() != cells) {
    g_.assign(cells, 0.0f);
    move_.assign(cells, 0);
    heading_.assign(cells, 0);
  }
  heap_.clear();
  const int w = map.width(), h = map.height();
  const float res = static_cast<float>(map.resolution());
  const float diag = res * std::numbers::sqrt2_v<float>;
  const float step_length[8] = {res, diag, res, diag, res, diag, res, diag};
  const int offset[8] = {1, 1 + w, w, w - 1, -1, -1 - w, -w, 1 - w};
  const int gx = static_cast<int>(goal % w), gy = static_cast<int>(goal / w);
  const int sx = static_cast<int>(start % w), sy = static_cast<int>(start / w);
  const float hw = static_cast<float>(options.heuristic_weight);
  coarse_.Reset(model, {gx, gy}, {sx, sy});
  // The coarse cost-to-goal, never below the octile distance; unreachable blocks prune.
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    const int lo = std::min(dx, dy), hi = std::max(dx, dy);
    const float octile = res * static_cast<float>(hi - lo) + diag * static_cast<float>(lo);
    return hw * std::max(octile, coarse_.Value({x, y}));
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto budget = std::chrono::duration<double, std::milli>(options.timeout_ms);
  auto out_of_budget = [&](int expansions) {
    if (options.max_expansions > 0 && expansions >= options.max_expansions) return true;
    return options.timeout_ms > 0 && (expansions & 255) == 0 &&
           std::chrono::steady_clock::now() - t0 > budget;
  };

  Result result;
  const std::vector<costmap::Cost>& costs = map.costs();

  // The backward flood: cells from which the goal is reachable. A forward move m from a onto b
  // is allowed when a is the start or not blocked, and b is the goal or fits entered by m.
  flood_marks_.Begin(cells);
  flood_.clear();
  std::size_t flood_head = 0;
  bool flooding = model.Multiplier(costs[goal]) != CostModel::kBlocked;
  if (flooding) {
    flood_marks_.Open(goal);
    flood_.push_back(goal);
  }
  // One flood step; false when the flood ran dry (no path) without meeting the search.
  auto flood_step = [&]() {
    if (!flooding) return true;
    if (flood_head == flood_.size()) return false;
    ++result.flood_expansions;
    const std::uint32_t b = flood_[flood_head++];
    const int bx = static_cast<int>(b % w), by = static_cast<int>(b / w);
    for (int m = 0; m < 8; ++m) {
      const int ax = bx - kMoveDx[m], ay = by - kMoveDy[m];
      if (ax < 0 || ay < 0 || ax >= w || ay >= h) continue;
      const std::uint32_t a = static_cast<std::uint32_t>(static_cast<int>(b) - offset[m]);
      if (flood_marks_.IsOpen(a)) continue;
      if (a != start && model.Multiplier(costs[a]) == CostModel::kBlocked) continue;
      if (b != goal && model.EntryHeading(b, m) < 0) continue;
      if (a == start || marks_.IsOpen(a) || marks_.IsClosed(a)) {
        flooding = false;  // the search has reached a cell that reaches the goal: done
        return true;
      }
      flood_marks_.Open(a);
      flood_.push_back(a);
    }
    return true;
  };
  const float h_start = heuristic(sx, sy);
  result.outcome = SearchOutcome::kNoPath;
  if (h_start == CostModel::kBlocked) {
    result.coarse_expansions = coarse_.expansions();
    return result;
  }
  g_[start] = 0.0f;
  marks_.Open(start);
  move_[start] = 0;
  heading_[start] = 0;
  heap_.Push(h_start, 0.0f, start);
  while (!heap_.empty()) {
    const SearchNode top = heap_.Pop();
    if (marks_.IsClosed(top.index) || top.g > g_[top.index]) continue;  // stale entry
    marks_.Close(top.index);
    if (top.index == goal) {
      result.outcome = SearchOutcome::kFound;
      break;
    }
    if (out_of_budget(++result.expansions)) {
      result.outcome = SearchOutcome::kTimeout;
      break;
    }
    if (flooding && result.expansions > options.flood_after_expansions &&
        (!flood_step() || !flood_step())) {
      break;  // kNoPath
    }
    const int x = static_cast<int>(top.index % w), y = static_cast<int>(top.index / w);
    const bool interior = x > 0 && y > 0 && x < w - 1 && y < h - 1;
    for (int m = 0; m < 8; ++m) {
      const int nx = x + kMoveDx[m], ny = y + kMoveDy[m];
      if (!interior && (nx < 0 || ny < 0 || nx >= w || ny >= h)) continue;
      const std::uint32_t n = static_cast<std::uint32_t>(static_cast<int>(top.index) + offset[m]);
      if (marks_.IsClosed(n)) continue;
      const float mult = model.Multiplier(costs[n]);
      if (mult == CostModel::kBlocked) continue;
      const float g = top.g + step_length[m] * mult;
      if (marks_.IsOpen(n) && g >= g_[n]) continue;
      const int heading = n == goal ? 2 * m : model.EntryHeading(n, m);
      if (heading < 0) continue;
      const float hn = heuristic(nx, ny);
      if (hn == CostModel::kBlocked) continue;
      g_[n] = g;
      marks_.Open(n);
      move_[n] = static_cast<std::uint8_t>(m);
      heading_[n] = static_cast<std::uint8_t>(heading);
      heap_.Push(g + hn, g, n);
      if (flooding && flood_marks_.IsOpen(n)) flooding = false;  // met: a path exists
    }
  }
  result.coarse_expansions = coarse_.expansions();
  if (result.outcome != SearchOutcome::kFound) return result;

  for (std::uint32_t c = goal;;
       c = static_cast<std::uint32_t>(static_cast<int>(c) - offset[move_[c]])) {
    result.cells.push_back(c);
    result.cost.push_back(g_[c]);
    result.headings.push_back(heading_[c]);
    if (c == start) break;
  }
  std::reverse(result.cells.begin(), result.cells.end());
  std::reverse(result.cost.begin(), result.cost.end());
  std::reverse(result.headings.begin(), result.headings.end());
  return result;
}

}  // namespace autochair::nav::planning
