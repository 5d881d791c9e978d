#include "nav/perception/speckle_filter.h"

#include <cmath>
#include <vector>

namespace autochair::nav::perception {
namespace {

// Cells counted densely within this distance of the base origin, m (beyond the camera's range).
constexpr float kExtent = 6.0f;

}  // namespace

int RemoveObstacleSpeckles(LabeledCloud& cloud, double cell_size, int min_support) {
  if (min_support <= 1) return 0;
  const float inv = static_cast<float>(1.0 / cell_size);
  const int half = static_cast<int>(std::ceil(kExtent * inv));
  const int side = 2 * half;
  std::vector<int> counts(static_cast<std::size_t>(side) * side, 0);
  auto index = [&](const Eigen::Vector3f& p) -> int {
    const int x = static_cast<int>(std::floor(p.x() * inv)) + half;
    const int y = static_cast<int>(std::floor(p.y() * inv)) + half;
    return (x < 0 || y < 0 || x >= side || y >= side) ? -1 : y * side + x;
  };
  const std::size_t n = cloud.points.size();
  std::vector<int> cell(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (cloud.labels[i] != PointLabel::kObstacle) continue;
    cell[i] = index(cloud.points[i]);
    if (cell[i] >= 0) ++counts[cell[i]];
  }
  std::size_t out = 0;
  int dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (cell[i] >= 0 && counts[cell[i]] < min_support) {
      ++dropped;
      continue;
    }
    cloud.points[out] = cloud.points[i];
    cloud.labels[out] = cloud.labels[i];
    ++out;
  }
  cloud.points.resize(out);
  cloud.labels.resize(out);
  return dropped;
}

}  // namespace autochair::nav::perception
