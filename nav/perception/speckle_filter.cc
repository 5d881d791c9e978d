#include "nav/perception/speckle_filter.h"

#include <cmath>
#include <vector>

#include "nav/perception/voxel_key.h"

namespace autochair::nav::perception {
namespace {

// Cells counted densely within this distance of the base origin, m (beyond the camera's range).
constexpr float kExtent = 6.0f;

}  // namespace

int RemoveObstacleSpeckles(LabeledCloud& cloud, double cell_size, int min_support) {
  return SpeckleFilter().Remove(cloud, cell_size, min_support);
}

int SpeckleFilter::Remove(LabeledCloud& cloud, double cell_size, int min_support) {
  if (min_support <= 1) return 0;
  const float inv = static_cast<float>(1.0 / cell_size);
  const int half = static_cast<int>(std::ceil(kExtent * inv));
  const int side = 2 * half;
  counts_.resize(static_cast<std::size_t>(side) * side, 0);  // the used part is all zero
  int* counts = counts_.data();
  auto index = [&](const Eigen::Vector3f& p) -> int {
    const int x = static_cast<int>(FastGridIndex(p.x(), inv)) + half;
    const int y = static_cast<int>(FastGridIndex(p.y(), inv)) + half;
    return (x < 0 || y < 0 || x >= side || y >= side) ? -1 : y * side + x;
  };
  const std::size_t n = cloud.points.size();
  cell_.assign(n, -1);
  int* cell = cell_.data();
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
  // Back to all zero for the next call: only the cells counted here.
  for (std::size_t i = 0; i < n; ++i) {
    if (cell[i] >= 0) counts[cell[i]] = 0;
  }
  cloud.points.resize(out);
  cloud.labels.resize(out);
  return dropped;
}

}  // namespace autochair::nav::perception
