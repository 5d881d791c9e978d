#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nav/costmap/layer.h"

namespace autochair::nav::costmap {

// A master cost grid and the layers that fill it (Nav2's LayeredCostmap, our own code).
// UpdateMap runs the two phases: every layer grows the bounds of what changed, the master is
// reset to `default_cost` inside them, then every layer writes its costs there in order.
class LayeredCostmap {
 public:
  explicit LayeredCostmap(Cost default_cost = kNoInformation) : default_cost_(default_cost) {}

  // Appends a layer (updated after the ones before it; add inflation last) and returns it.
  template <class L>
  L& AddLayer(std::unique_ptr<L> layer) {
    L& ref = *layer;
    layer->MatchMaster(master_);
    layers_.push_back(std::move(layer));
    return ref;
  }

  // A new geometry: every cell is reset and the next update covers the whole grid.
  void Resize(const Eigen::Vector2d& origin, double resolution, int width, int height);
  // Moves the grid by whole cells (the nearest to `origin`), keeping the cells that stay inside;
  // the next update covers the whole grid.
  void MoveOrigin(const Eigen::Vector2d& origin);

  // Runs both phases at the chair's pose and returns the window of cells that were updated.
  CellWindow UpdateMap(const Pose2& map_T_base);

  // False when any layer is stale at `now`: consumers must stop the chair.
  bool IsCurrent(Time now) const;
  // The names of the stale layers, for messages.
  std::vector<std::string> StaleLayers(Time now) const;

  const Costmap& costmap() const { return master_; }
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
  Cost default_cost() const { return default_cost_; }

 private:
  Costmap master_;
  Cost default_cost_;
  std::vector<std::unique_ptr<Layer>> layers_;
  bool full_update_ = true;  // after a resize or move
};

}  // namespace autochair::nav::costmap
