#include "nav/doors/door_selection.h"

#include <algorithm>
#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::doors {
namespace {

// cos(15 degrees): walls closer than this in angle hold the same opening.
constexpr float kSameWallCos = 0.966f;

bool SameOpening(const Door& a, const Door& b) {
  return std::abs(a.normal.dot(b.normal)) >= kSameWallCos &&
         (a.centre - b.centre).norm() < 0.5f * std::max(a.width_m, b.width_m);
}

bool Better(const Door& a, const Door& b) {
  if (a.confidence != b.confidence) return a.confidence > b.confidence;
  return a.width_m < b.width_m;
}

}  // namespace

std::vector<Door> MergeDoors(std::vector<Door> doors, const Eigen::Vector2f& viewpoint) {
  std::sort(doors.begin(), doors.end(), Better);
  std::vector<Door> kept;
  for (const Door& d : doors) {
    const bool duplicate =
        std::any_of(kept.begin(), kept.end(), [&](const Door& k) { return SameOpening(k, d); });
    if (!duplicate) kept.push_back(d);
  }
  std::stable_sort(kept.begin(), kept.end(), [&](const Door& a, const Door& b) {
    return (a.centre - viewpoint).squaredNorm() < (b.centre - viewpoint).squaredNorm();
  });
  return kept;
}

Result<Door> PickDoor(const std::vector<Door>& doors, const Eigen::Vector2f& point,
                      std::optional<float> heading_rad, float max_bearing_rad) {
  const Door* best = nullptr;
  float best_distance = 0.0f;
  for (const Door& d : doors) {
    const Eigen::Vector2f to = d.centre - point;
    if (heading_rad) {
      const double bearing = std::atan2(to.y(), to.x());
      if (std::abs(NormalizeAngle(bearing - *heading_rad)) > max_bearing_rad) continue;
    }
    const float distance = to.norm();
    if (best == nullptr || distance < best_distance) {
      best = &d;
      best_distance = distance;
    }
  }
  if (best == nullptr) {
    return Status::Error("no_door", "no detected door lies within the bearing limit");
  }
  return *best;
}

}  // namespace autochair::nav::doors
