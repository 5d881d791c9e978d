#include "nav/costmap/static_layer.h"

#include <algorithm>

namespace autochair::nav::costmap {

void StaticLayer::SetMap(const Grid& map, std::uint64_t version) {
  if (version_ == version) return;
  map_ = CostmapFromGrid(map, options_.occupied_threshold);
  version_ = version;
  changed_ = true;
}

void StaticLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  if (!changed_) return;
  changed_ = false;
  bounds.Expand(Bounds::Everything());  // the old map's cells change too
}

void StaticLayer::UpdateCosts(Costmap& master, const CellWindow& window) {
  if (!has_map()) return;
  if (map_.SameGeometry(master)) {
    for (int y = window.y0; y < window.y1; ++y) {
      const std::size_t row = master.Index({window.x0, y});
      std::copy(map_.costs().begin() + row, map_.costs().begin() + row + (window.x1 - window.x0),
                master.costs().begin() + row);
    }
    return;
  }
  for (int y = window.y0; y < window.y1; ++y) {
    for (int x = window.x0; x < window.x1; ++x) {
      const std::optional<CellIndex> c = map_.WorldToCell(master.CellCenter({x, y}));
      master.at({x, y}) = c ? map_.at(*c) : kNoInformation;
    }
  }
}

}  // namespace autochair::nav::costmap
