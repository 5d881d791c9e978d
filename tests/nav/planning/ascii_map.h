#pragma once

#include <string>
#include <vector>

#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"

namespace autochair::nav::planning::testing {

// An ASCII map fixture, rows top to bottom (the first row is the map's top, as drawn): '#' an
// obstacle, '?' unknown, anything else free. Each character is a square `char_m` metres wide,
// made of char_m / resolution cells; the map's lower-left corner is at the origin.
costmap::Costmap CostmapFromAscii(const std::vector<std::string>& rows, double char_m = 0.1,
                                  double resolution = 0.05);

// The default chair's footprint and inflation, and an ASCII map inflated with them.
costmap::Footprint DefaultFootprint();
costmap::InflationProfile DefaultProfile(double resolution = 0.05);
costmap::Costmap InflatedAscii(const std::vector<std::string>& rows, double char_m = 0.1,
                               double resolution = 0.05);

}  // namespace autochair::nav::planning::testing
