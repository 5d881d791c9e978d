#include "nav/costmap/voxel_layer.h"

namespace autochair::nav::costmap {

void VoxelLayer::SetObstacles(ProjectedObstacles obstacles) {
  NoteStamp(obstacles.stamp);
  next_ = std::move(obstacles);
}

void VoxelLayer::UpdateBounds(const Pose2&, Bounds& bounds) {
  if (!next_) return;
  // The old cells change (to nothing) and so do the new ones.
  for (const Eigen::Vector2d& p : marked_) {
    if (const std::optional<CellIndex> c = grid_.WorldToCell(p)) grid_.at(*c) = kNoInformation;
    bounds.Expand(p);
  }
  marked_.clear();
  for (const Eigen::Vector2d& p : next_->cells) {
    const std::optional<CellIndex> c = grid_.WorldToCell(p);
    if (!c) continue;  // outside the window
    grid_.at(*c) = kLethalCost;
    marked_.push_back(p);
    bounds.Expand(p);
  }
  next_.reset();
}

}  // namespace autochair::nav::costmap
