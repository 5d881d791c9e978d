#pragma once

#include <cstdint>
#include <optional>

#include "nav/core/grid.h"
#include "nav/costmap/costmap_options.h"
#include "nav/costmap/layer.h"

namespace autochair::nav::costmap {

// The active map version's walls and unknown space. It overwrites the master (it comes first).
// On a master with another geometry (the rolling window) each cell takes the map's cost at its
// centre.
class StaticLayer : public Layer {
 public:
  explicit StaticLayer(const StaticLayerOptions& options = {}) : options_(options) {}

  // Replaces the map when `version` differs from the current one; the same version is a no-op.
  void SetMap(const Grid& map, std::uint64_t version);
  bool has_map() const { return version_.has_value(); }
  std::optional<std::uint64_t> version() const { return version_; }
  // The map as costs (CostmapFromGrid with the occupied threshold).
  const Costmap& map() const { return map_; }

  std::string_view name() const override { return "static"; }
  void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) override;
  void UpdateCosts(Costmap& master, const CellWindow& window) override;
  // Without a map there is nothing to drive on.
  bool IsCurrent(Time) const override { return has_map(); }

 private:
  StaticLayerOptions options_;
  Costmap map_;
  std::optional<std::uint64_t> version_;
  bool changed_ = false;
};

}  // namespace autochair::nav::costmap
