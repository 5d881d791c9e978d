#include "nav/planning/local_path.h"

#include "nav/core/angle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autochair::nav::planning {

LocalPath::LocalPath(std::vector<Pose2> poses) : poses_(std::move(poses)) {
  s_.reserve(poses_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (i > 0) s += (poses_[i].translation() - poses_[i - 1].translation()).norm();
    s_.push_back(s);
  }
}

double LocalPath::SegmentYaw(std::size_t i) const {
  constexpr double kMinLength = 1e-6;  // m
  for (std::size_t j = i; j + 1 < poses_.size(); ++j) {
    const Eigen::Vector2d d = poses_[j + 1].translation() - poses_[j].translation();
    if (d.norm() > kMinLength) return std::atan2(d.y(), d.x());
  }
  for (std::size_t j = std::min(i, poses_.size() - 1); j > 0; --j) {
    const Eigen::Vector2d d = poses_[j].translation() - poses_[j - 1].translation();
    if (d.norm() > kMinLength) return std::atan2(d.y(), d.x());
  }
  return poses_.back().yaw();
}

PathPoint LocalPath::Nearest(const Eigen::Vector2d& p, double s_min, double s_max) const {
  PathPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (poses_.empty()) return best;
  if (poses_.size() == 1) {
    best.point = poses_[0].translation();
    best.distance = (p - best.point).norm();
    best.yaw = poses_[0].yaw();
    return best;
  }
  // First segment ending at or after s_min.
  std::size_t i = std::lower_bound(s_.begin(), s_.end(), s_min) - s_.begin();
  i = i > 0 ? i - 1 : 0;
  std::size_t best_i = i;
  for (; i + 1 < poses_.size() && s_[i] <= s_max; ++i) {
    const Eigen::Vector2d a = poses_[i].translation(), b = poses_[i + 1].translation();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * ab;
    const double d = (p - q).norm();
    if (d < best.distance) {
      best.distance = d;
      best.point = q;
      best.s = s_[i] + t * (s_[i + 1] - s_[i]);
      best_i = i;
    }
  }
  best.yaw = SegmentYaw(best_i);
  return best;
}

PathPoint LocalPath::At(double s) const {
  PathPoint out;
  if (poses_.empty()) return out;
  s = std::clamp(s, 0.0, length());
  std::size_t i = std::upper_bound(s_.begin(), s_.end(), s) - s_.begin();
  i = i > 0 ? i - 1 : 0;
  if (i + 1 >= poses_.size()) {
    out.point = poses_.back().translation();
    out.s = length();
    out.yaw = SegmentYaw(poses_.size() - 1);
    return out;
  }
  const double len = s_[i + 1] - s_[i];
  const double t = len > 0 ? (s - s_[i]) / len : 0.0;
  out.point = poses_[i].translation() + t * (poses_[i + 1].translation() - poses_[i].translation());
  out.s = s;
  out.yaw = SegmentYaw(i);
  return out;
}

double LocalPath::NextCorner(double s_from, double s_to, double angle, double span) const {
  constexpr double kStep = 0.05;  // m
  const double end = std::min(s_to, length());
  for (double s = std::max(0.0, s_from); s + kStep <= end; s += kStep) {
    if (std::abs(NormalizeAngle(At(s + span).yaw - At(s).yaw)) >= angle) {
      return std::min(s + span, end);
    }
  }
  return end;
}

}  // namespace autochair::nav::planning
