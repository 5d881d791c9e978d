#include "nav/perception/projection.h"

#include <algorithm>
#include <cstdint>
#include <iterator>

#include "nav/perception/voxel_key.h"

namespace autochair::nav::perception {
namespace {

// Sorted, unique keys: a few thousand cells per frame, so sort + unique beats a hash set and
// gives a deterministic order.
void SortUnique(std::vector<std::uint64_t>& keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

std::vector<Eigen::Vector2f> Centres(const std::vector<std::uint64_t>& keys, float size) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(keys.size());
  for (std::uint64_t key : keys) {
    out.emplace_back((static_cast<float>(UnpackAxis(key, 0)) + 0.5f) * size,
                     (static_cast<float>(UnpackAxis(key, 1)) + 0.5f) * size);
  }
  return out;
}

}  // namespace

ProjectedCells ProjectToCells(const LabeledCloud& cloud, double cell_size) {
  const float size = static_cast<float>(cell_size);
  const float inverse = static_cast<float>(1.0 / cell_size);
  std::vector<std::uint64_t> obstacle, dropoff, ground;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const std::uint64_t key = PackKey(GridIndex(p.x(), inverse), GridIndex(p.y(), inverse), 0);
    switch (cloud.labels[i]) {
      case PointLabel::kObstacle:
        obstacle.push_back(key);
        break;
      case PointLabel::kDropOff:
        dropoff.push_back(key);
        break;
      case PointLabel::kGround:
        ground.push_back(key);
        break;
      case PointLabel::kIgnored:
        break;
    }
  }
  SortUnique(obstacle);
  SortUnique(dropoff);
  SortUnique(ground);
  std::vector<std::uint64_t> blocked;
  std::set_union(obstacle.begin(), obstacle.end(), dropoff.begin(), dropoff.end(),
                 std::back_inserter(blocked));
  std::vector<std::uint64_t> free;
  std::set_difference(ground.begin(), ground.end(), blocked.begin(), blocked.end(),
                      std::back_inserter(free));
  ProjectedCells out;
  out.obstacle = Centres(obstacle, size);
  out.dropoff = Centres(dropoff, size);
  out.ground = Centres(free, size);
  return out;
}

}  // namespace autochair::nav::perception
