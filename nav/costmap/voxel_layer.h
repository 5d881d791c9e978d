#pragma once

#include <optional>
#include <vector>

#include "nav/costmap/costmap_options.h"
#include "nav/costmap/layer.h"
#include "nav/costmap/sensor_data.h"

namespace autochair::nav::costmap {

// The 3D obstacle memory projected to the floor. The memory does its own clearing, so each
// update replaces the layer's content: the new cells are lethal, everything else leaves the
// master alone.
class VoxelLayer : public SensorGridLayer {
 public:
  explicit VoxelLayer(const VoxelLayerOptions& options = {}) : SensorGridLayer(options.max_age_s) {}

  // Replaces the content at the next UpdateBounds.
  void SetObstacles(ProjectedObstacles obstacles);

  std::string_view name() const override { return "voxel"; }
  void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) override;

 private:
  std::vector<Eigen::Vector2d> marked_;     // cells currently lethal in grid_, m
  std::optional<ProjectedObstacles> next_;  // waiting for UpdateBounds
};

}  // namespace autochair::nav::costmap
