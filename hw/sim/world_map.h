#pragma once

#include "hw/sim/world.h"
#include "nav/core/chair_model.h"
#include "nav/core/grid.h"

namespace autochair::hw::sim {

// The world's ground-truth occupancy map, as a perfect SLAM run would give it: every static
// solid in the chair's height band (walls, door parts, furniture) and every floor hole is
// occupied, everything else inside the world's bounds (plus `margin_m`) is free. People move,
// so they are not in it. Cells are `resolution_m` wide.
nav::Grid WorldOccupancyGrid(const World& world, const nav::ChairModel& chair,
                             double resolution_m = 0.05, double margin_m = 1.0);

}  // namespace autochair::hw::sim
