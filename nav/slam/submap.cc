#include "nav/slam/submap.h"

#include <cstdlib>

#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {

Status SubmapOptions::Validate() const {
  if (Status s = CheckOptionRanges(*this); !s.ok()) return s;
  if (min_probability >= miss_probability || max_probability <= hit_probability) {
    return Status::Error("invalid_config",
                         "min_probability < miss_probability and hit_probability < "
                         "max_probability are required");
  }
  return Status::Ok();
}

RangeInserter::RangeInserter(const SubmapOptions& options)
    : hit_table_(ProbabilityGrid::OddsTable(options.hit_probability, options.min_probability,
                                            options.max_probability)),
      miss_table_(ProbabilityGrid::OddsTable(options.miss_probability, options.min_probability,
                                             options.max_probability)),
      insert_free_space_(options.insert_free_space) {}

void RangeInserter::Insert(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& hits,
                           ProbabilityGrid& grid) const {
  Eigen::Vector2d lo = origin, hi = origin;
  for (const Eigen::Vector2d& h : hits) {
    lo = lo.cwiseMin(h);
    hi = hi.cwiseMax(h);
  }
  grid.GrowToInclude(lo, hi);
  const GridGeometry& g = grid.geometry();
  // Hits first: a cell with a return in this scan is not also cleared by a neighbouring ray.
  for (const Eigen::Vector2d& h : hits) grid.ApplyOnce(g.WorldToCellUnchecked(h), hit_table_);
  if (insert_free_space_) {
    const CellIndex from = g.WorldToCellUnchecked(origin);
    for (const Eigen::Vector2d& h : hits) {
      // Bresenham from the sensor's cell to (not including) the return's cell.
      const CellIndex to = g.WorldToCellUnchecked(h);
      const int dx = std::abs(to.x - from.x), dy = -std::abs(to.y - from.y);
      const int sx = from.x < to.x ? 1 : -1, sy = from.y < to.y ? 1 : -1;
      int err = dx + dy, x = from.x, y = from.y;
      while (x != to.x || y != to.y) {
        grid.ApplyOnce({x, y}, miss_table_);
        const int e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
        }
      }
    }
  }
  grid.FinishUpdate();
}

}  // namespace autochair::nav::slam
