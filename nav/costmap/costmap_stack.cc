#include "nav/costmap/costmap_stack.h"

#include <cmath>
#include <memory>

namespace autochair::nav::costmap {

CostmapStack::CostmapStack(const CostmapOptions& options, const Footprint& footprint, bool rolling,
                           LayerChoice choice)
    : layered_(kNoInformation), footprint_(footprint), rolling_(rolling) {
  if (rolling) {
    const LocalCostmapOptions& local = options.local;
    const int w = std::max(2, static_cast<int>(std::lround(local.width / local.resolution)));
    const int h = std::max(2, static_cast<int>(std::lround(local.height / local.resolution)));
    layered_.Resize(Eigen::Vector2d(-0.5 * w, -0.5 * h) * local.resolution, local.resolution, w, h);
  }
  if (choice.use_static) {
    static_ = &layered_.AddLayer(std::make_unique<StaticLayer>(options.static_layer));
  }
  if (choice.use_obstacle) {
    obstacle_ = &layered_.AddLayer(std::make_unique<ObstacleLayer>(options.obstacle_layer));
  }
  if (choice.use_voxel) {
    voxel_ = &layered_.AddLayer(std::make_unique<VoxelLayer>(options.voxel_layer));
  }
  if (choice.use_zones) {
    zones_ = &layered_.AddLayer(std::make_unique<ZoneLayer>(options.zone_layer));
  }
  inflation_ = &layered_.AddLayer(std::make_unique<InflationLayer>(options.inflation, footprint));
}

CostmapStack CostmapStack::Global(const CostmapOptions& options, const Footprint& footprint) {
  const GlobalCostmapOptions& g = options.global;
  return CostmapStack(options, footprint, /*rolling=*/false,
                      {true, g.use_obstacle_layer, g.use_voxel_layer, g.use_zone_layer});
}

CostmapStack CostmapStack::Local(const CostmapOptions& options, const Footprint& footprint) {
  const LocalCostmapOptions& l = options.local;
  return CostmapStack(
      options, footprint, /*rolling=*/true,
      {l.use_static_layer, l.use_obstacle_layer, l.use_voxel_layer, l.use_zone_layer});
}

void CostmapStack::SetMap(const Grid& map, std::uint64_t version) {
  if (!static_) return;
  if (static_->version() == version) return;
  static_->SetMap(map, version);
  if (!rolling_ && !static_->map().SameGeometry(costmap())) {
    layered_.Resize(map.origin(), map.resolution(), map.width(), map.height());
  }
}

void CostmapStack::SetZones(std::vector<Zone> zones) {
  if (zones_) zones_->SetZones(std::move(zones));
}

void CostmapStack::AddObservation(ObstacleObservation observation) {
  if (obstacle_) obstacle_->AddObservation(std::move(observation));
}

void CostmapStack::SetProjectedObstacles(ProjectedObstacles obstacles) {
  if (voxel_) voxel_->SetObstacles(std::move(obstacles));
}

CellWindow CostmapStack::Update(const Pose2& map_T_base) {
  const Costmap& master = costmap();
  if (master.width() == 0 || master.height() == 0) return {};
  if (rolling_) {
    // The origin that puts the chair at the window's centre, on whole cells.
    const Eigen::Vector2d half(master.width_m() / 2, master.height_m() / 2);
    layered_.MoveOrigin(map_T_base.translation() - half);
  }
  return layered_.UpdateMap(map_T_base);
}

std::optional<double> CostmapStack::SpeedLimitAt(const Eigen::Vector2d& p) const {
  return zones_ ? zones_->SpeedLimitAt(p) : std::nullopt;
}

}  // namespace autochair::nav::costmap
