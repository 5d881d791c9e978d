#include "nav/costmap/inflation_layer.h"

namespace autochair::nav::costmap {

void InflationLayer::MatchMaster(const Costmap& master) {
  if (profile_.resolution() != master.resolution()) {
    profile_ = InflationProfile(options_, footprint_, master.resolution());
  }
}

void InflationLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  // One cell more than the radius, matching InflateWindow's margin.
  bounds.Grow((profile_.radius_cells() + 1) * profile_.resolution());
}

void InflationLayer::UpdateCosts(Costmap& master, const CellWindow& window) {
  InflateWindow(master, window, profile_, scratch_);
}

}  // namespace autochair::nav::costmap
