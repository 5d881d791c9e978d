#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/grid.h"
#include "nav/costmap/costmap_options.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation_layer.h"
#include "nav/costmap/layered_costmap.h"
#include "nav/costmap/obstacle_layer.h"
#include "nav/costmap/static_layer.h"
#include "nav/costmap/voxel_layer.h"
#include "nav/costmap/zone_layer.h"

namespace autochair::nav::costmap {

// The two costmaps of the stack, with their layers wired up:
//   Global: sized to the static map (resized when a map of another geometry arrives); layers
//           static, [obstacle], [voxel], [zones], inflation per CostmapOptions::global.
//   Local:  a rolling window (default 4 m × 4 m at 5 cm) re-centred on the chair at every
//           Update, keeping the cells that stay inside; layers [static], [obstacle], [voxel],
//           [zones], inflation per CostmapOptions::local.
// Feeding data to a layer the costmap lacks is a no-op. Movable, not copyable.
class CostmapStack {
 public:
  static CostmapStack Global(const CostmapOptions& options, const Footprint& footprint);
  static CostmapStack Local(const CostmapOptions& options, const Footprint& footprint);

  // The active map; a repeated version is a no-op. The global costmap takes its geometry.
  void SetMap(const Grid& map, std::uint64_t version);
  void SetZones(std::vector<Zone> zones);
  void AddObservation(ObstacleObservation observation);
  void SetProjectedObstacles(ProjectedObstacles obstacles);

  // Re-centres a rolling costmap on the chair, then updates the layers. Returns the window of
  // cells that changed (empty when nothing did). A global costmap without a map does nothing.
  CellWindow Update(const Pose2& map_T_base);

  // False when any layer is stale (or the map is missing): stop the chair.
  bool IsCurrent(Time now) const { return layered_.IsCurrent(now); }
  std::vector<std::string> StaleLayers(Time now) const { return layered_.StaleLayers(now); }

  const Costmap& costmap() const { return layered_.costmap(); }
  const LayeredCostmap& layered() const { return layered_; }
  // Inflation at this costmap's resolution: CostAtDistance, circumscribed_cost, ….
  const InflationProfile& inflation() const { return inflation_->profile(); }
  const Footprint& footprint() const { return footprint_; }
  bool rolling() const { return rolling_; }
  // The zones' speed cap at a map-frame point, m/s (nullopt outside zones or without zones).
  std::optional<double> SpeedLimitAt(const Eigen::Vector2d& p) const;

  // Layers, or nullptr when this costmap does not have them.
  StaticLayer* static_layer() const { return static_; }
  ObstacleLayer* obstacle_layer() const { return obstacle_; }
  VoxelLayer* voxel_layer() const { return voxel_; }
  ZoneLayer* zone_layer() const { return zones_; }

 private:
  struct LayerChoice {
    bool use_static, use_obstacle, use_voxel, use_zones;
  };
  CostmapStack(const CostmapOptions& options, const Footprint& footprint, bool rolling,
               LayerChoice layers);

  LayeredCostmap layered_;
  Footprint footprint_;
  bool rolling_;
  StaticLayer* static_ = nullptr;
  ObstacleLayer* obstacle_ = nullptr;
  VoxelLayer* voxel_ = nullptr;
  ZoneLayer* zones_ = nullptr;
  InflationLayer* inflation_ = nullptr;
};

}  // namespace autochair::nav::costmap
