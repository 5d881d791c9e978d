#include "tests/nav/planning/reference_dijkstra.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace autochair::nav::planning::testing {

ReferenceDijkstra::Result ReferenceDijkstra::Search(const costmap::Costmap& map, CellIndex start,
                                                    CellIndex goal) {
  Result result;
  if (!map.Contains(start) || !map.Contains(goal)) return result;
  const std::size_t cells = map.costs().size();
  dist_.assign(cells, std::numeric_limits<float>::infinity());
  parent_.resize(cells);
  done_.assign(cells, 0);
  heap_.clear();
  const int w = map.width(), h = map.height();
  const auto& costs = map.costs();
  const std::uint32_t s = static_cast<std::uint32_t>(map.Index(start));
  const std::uint32_t g = static_cast<std::uint32_t>(map.Index(goal));
  if (costs[s] >= costmap::kInscribedCost || costs[g] >= costmap::kInscribedCost) return result;
  const float r = static_cast<float>(map.resolution());
  const float d = r * std::sqrt(2.0f);
  const int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  const int dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const float step[8] = {r, d, r, d, r, d, r, d};
  dist_[s] = 0.0f;
  heap_.push_back({0.0f, s});
  const auto later = std::greater<std::pair<float, std::uint32_t>>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [du, u] = heap_.back();
    heap_.pop_back();
    if (done_[u]) continue;
    done_[u] = 1;
    if (u == g) break;
    const int x = static_cast<int>(u % w), y = static_cast<int>(u / w);
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const std::uint32_t v = static_cast<std::uint32_t>(ny * w + nx);
      if (done_[v] || costs[v] >= costmap::kInscribedCost) continue;
      const float dv = du + step[k];
      if (dv < dist_[v]) {
        dist_[v] = dv;
        parent_[v] = u;
        heap_.push_back({dv, v});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
  if (!done_[g]) return result;
  result.found = true;
  result.length = dist_[g];
  for (std::uint32_t c = g;; c = parent_[c]) {
    result.cells.push_back(c);
    if (c == s) break;
  }
  std::reverse(result.cells.begin(), result.cells.end());
  return result;
}

}  // namespace autochair::nav::planning::testing
