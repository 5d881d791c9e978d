#include "nav/costmap/costmap.h"

namespace autochair::nav::costmap {

Cost CostFromOccupancy(std::int8_t occupancy, int occupied_threshold) {
  if (occupancy < 0) return kNoInformation;
  return occupancy >= occupied_threshold ? kLethalCost : kFreeCost;
}

Costmap CostmapFromGrid(const Grid& grid, int occupied_threshold) {
  Costmap map(grid.origin(), grid.resolution(), grid.width(), grid.height());
  for (std::size_t i = 0; i < grid.cells().size(); ++i) {
    map.costs()[i] = CostFromOccupancy(grid.cells()[i], occupied_threshold);
  }
  return map;
}

}  // namespace autochair::nav::costmap
