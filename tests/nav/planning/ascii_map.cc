#include "tests/nav/planning/ascii_map.h"

#include <cassert>
#include <cmath>

#include "nav/core/chair_model.h"

namespace autochair::nav::planning::testing {

costmap::Costmap CostmapFromAscii(const std::vector<std::string>& rows, double char_m,
                                  double resolution) {
  const int k = static_cast<int>(std::lround(char_m / resolution));
  assert(k >= 1 && !rows.empty());
  const int w = static_cast<int>(rows.front().size()), h = static_cast<int>(rows.size());
  costmap::Costmap map(Eigen::Vector2d::Zero(), resolution, w * k, h * k, costmap::kFreeCost);
  for (int r = 0; r < h; ++r) {
    assert(static_cast<int>(rows[r].size()) == w);
    for (int c = 0; c < w; ++c) {
      const char ch = rows[r][c];
      const costmap::Cost cost = ch == '#'   ? costmap::kLethalCost
                                 : ch == '?' ? costmap::kNoInformation
                                             : costmap::kFreeCost;
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) map.at({c * k + dx, (h - 1 - r) * k + dy}) = cost;
      }
    }
  }
  return map;
}

costmap::Footprint DefaultFootprint() { return costmap::Footprint::FromChair(ChairModel{}); }

costmap::InflationProfile DefaultProfile(double resolution) {
  return costmap::InflationProfile(costmap::InflationOptions{}, DefaultFootprint(), resolution);
}

costmap::Costmap InflatedAscii(const std::vector<std::string>& rows, double char_m,
                               double resolution) {
  costmap::Costmap map = CostmapFromAscii(rows, char_m, resolution);
  costmap::Inflate(map, DefaultProfile(resolution), map);
  return map;
}

}  // namespace autochair::nav::planning::testing
