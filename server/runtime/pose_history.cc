#include "server/runtime/pose_history.h"

namespace autochair::server {

void PoseHistory::Add(const nav::Stamped<nav::Pose2>& pose) {
  if (!poses_.empty() && pose.stamp <= poses_.back().stamp) return;
  poses_.push_back(pose);
  while (nav::ToSeconds(poses_.back().stamp - poses_.front().stamp) > keep_s_) poses_.pop_front();
}

std::optional<nav::Pose2> PoseHistory::At(nav::Time stamp) const {
  if (poses_.empty()) return std::nullopt;
  const auto& newest = poses_.back();
  if (stamp >= newest.stamp) {
    if (nav::ToSeconds(stamp - newest.stamp) > extrapolate_s_) return std::nullopt;
    return newest.value;
  }
  for (std::size_t i = poses_.size() - 1; i > 0; --i) {
    const auto& a = poses_[i - 1];
    const auto& b = poses_[i];
    if (stamp < a.stamp) continue;
    const double span = nav::ToSeconds(b.stamp - a.stamp);
    const double f = span > 0 ? nav::ToSeconds(stamp - a.stamp) / span : 1.0;
    const nav::Pose2 delta = nav::Pose2::Between(a.value, b.value);
    return a.value * nav::Pose2(f * delta.x(), f * delta.y(), f * delta.yaw());
  }
  return std::nullopt;  // older than the history: too old to place
}

}  // namespace autochair::server
