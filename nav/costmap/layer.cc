#include "nav/costmap/layer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace autochair::nav::costmap {

void ReframeKeeping(Costmap& grid, const Costmap& target, Cost fill) {
  if (grid.SameGeometry(target)) return;
  Costmap next(target.origin(), target.resolution(), target.width(), target.height(), fill);
  if (grid.resolution() == target.resolution() && grid.width() > 0 && grid.height() > 0) {
    const Eigen::Vector2d shift = (target.origin() - grid.origin()) / target.resolution();
    const Eigen::Vector2d rounded = shift.array().round();
    if ((shift - rounded).cwiseAbs().maxCoeff() < 1e-6) {
      // Cell (x, y) of `next` is cell (x + dx, y + dy) of `grid`.
      const int dx = static_cast<int>(rounded.x()), dy = static_cast<int>(rounded.y());
      const int x0 = std::max(0, -dx), x1 = std::min(next.width(), grid.width() - dx);
      const int y0 = std::max(0, -dy), y1 = std::min(next.height(), grid.height() - dy);
      for (int y = y0; y < y1 && x0 < x1; ++y) {
        const Cost* src = &grid.costs()[grid.Index({x0 + dx, y + dy})];
        std::copy(src, src + (x1 - x0), &next.costs()[next.Index({x0, y})]);
      }
    }
  }
  grid = std::move(next);
}

void SensorGridLayer::MatchMaster(const Costmap& master) {
  ReframeKeeping(grid_, master, kNoInformation);
}

void SensorGridLayer::UpdateCosts(Costmap& master, const CellWindow& window) {
  assert(grid_.SameGeometry(master));
  for (int y = window.y0; y < window.y1; ++y) {
    const std::size_t row = master.Index({0, y});
    for (int x = window.x0; x < window.x1; ++x) {
      Cost& m = master.costs()[row + x];
      m = CombineMax(m, grid_.costs()[row + x]);
    }
  }
}

bool SensorGridLayer::IsCurrent(Time now) const { return IsFresh(last_stamp_, now, max_age_s_); }

void SensorGridLayer::NoteStamp(Time stamp) {
  if (!last_stamp_ || stamp > *last_stamp_) last_stamp_ = stamp;
}

bool IsFresh(std::optional<Time> stamp, Time now, double max_age_s) {
  if (!stamp) return false;
  if (max_age_s <= 0) return true;
  return ToSeconds(now - *stamp) <= max_age_s;
}

}  // namespace autochair::nav::costmap
