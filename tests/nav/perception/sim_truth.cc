#include "tests/nav/perception/sim_truth.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "tests/nav/perception/scene_metrics.h"

namespace autochair::nav::perception::testing {

using hw::sim::HitClass;

SimTruth SimTruthCells(const hw::sim::SimCameraFrame& f, const CameraMount& mount,
                       const PerceptionOptions& o, double max_depth) {
  const auto& k = f.frame.intrinsics;
  const Eigen::Isometry3d base_T_camera = mount.base_T_camera();
  // Per cell: bit 0 obstacle, bit 1 drop-off, bit 2 ground.
  std::unordered_map<std::int64_t, std::uint8_t> cells;
  const double cell = o.cell_size;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const double z = f.true_depth_m[i];
      if (z < o.min_range || z > max_depth) continue;
      const Eigen::Vector3d p =
          base_T_camera * Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      std::uint8_t bit = 0;
      switch (f.labels[i]) {
        case HitClass::kFloor:
          bit = p.z() < -o.max_step_down ? 2 : (std::abs(p.z()) < 0.01 ? 4 : 0);
          break;
        case HitClass::kHoleSide:
          bit = 2;
          break;
        case HitClass::kWall:
        case HitClass::kDoorLeaf:
        case HitClass::kBox:
        case HitClass::kCylinder:
        case HitClass::kPerson:
          bit = (p.z() > 0.02 && p.z() < o.max_obstacle_height) ? 1 : 0;
          break;
        case HitClass::kNothing:
          break;
      }
      if (!bit) continue;
      const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x() / cell));
      const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y() / cell));
      cells[(cx << 32) ^ (cy & 0xffffffff)] |= bit;
    }
  }
  SimTruth t;
  for (const auto& [key, bits] : cells) {
    const float x = (static_cast<float>(key >> 32) + 0.5f) * static_cast<float>(cell);
    const float y = (static_cast<float>(static_cast<std::int32_t>(key & 0xffffffff)) + 0.5f) *
                    static_cast<float>(cell);
    if (bits & 1) t.obstacles.emplace_back(x, y);
    if (bits & 2) t.dropoffs.emplace_back(x, y);
    if ((bits & 4) && !(bits & 3)) t.ground.emplace_back(x, y);
  }
  return t;
}

void SimScore::Add(const PerceptionFrame& result, const SimTruth& truth, double cell) {
  const CellScore obs = ScoreCells(result.obstacle_cells, truth.obstacles, cell);
  recall_hit += obs.recall * obs.truth;
  recall_n += obs.truth;
  precision_hit += obs.precision * obs.detected;
  precision_n += obs.detected;
  std::vector<Eigen::Vector2f> blocked = result.obstacle_cells;
  blocked.insert(blocked.end(), result.dropoff_cells.begin(), result.dropoff_cells.end());
  const CellScore drop = ScoreCells(blocked, truth.dropoffs, cell);
  drop_hit += drop.recall * drop.truth;
  drop_n += drop.truth;
  std::vector<Eigen::Vector2f> truth_blocked = truth.obstacles;
  truth_blocked.insert(truth_blocked.end(), truth.dropoffs.begin(), truth.dropoffs.end());
  false_sum += GroundFalseObstacleRate(blocked, truth.ground, truth_blocked, cell) *
               static_cast<double>(truth.ground.size());
  ground_n += static_cast<double>(truth.ground.size());
}

}  // namespace autochair::nav::perception::testing
