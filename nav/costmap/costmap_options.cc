#include "nav/costmap/costmap_options.h"

namespace autochair::nav::costmap {

Status CostmapOptions::Validate() const {
  if (Status s = inflation.Validate(); !s.ok()) return s;
  if (obstacle_layer.raytrace_max_range < obstacle_layer.obstacle_max_range) {
    return Status::Error("invalid_config",
                         "obstacle_layer.raytrace_max_range is less than obstacle_max_range: "
                         "marked obstacles could never be cleared");
  }
  if (local.width < 2 * local.resolution || local.height < 2 * local.resolution) {
    return Status::Error("invalid_config", "local.width/height must span at least two cells");
  }
  return Status::Ok();
}

}  // namespace autochair::nav::costmap
