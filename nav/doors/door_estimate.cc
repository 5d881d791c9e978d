#include "nav/doors/door_estimate.h"

#include <algorithm>

namespace autochair::nav::doors {
namespace {

// Sightings averaged at most: later ones still move the estimate (1/kMaxWeight each), so it
// follows the nearer, better views.
constexpr int kMaxWeight = 10;

}  // namespace

bool DoorEstimate::Add(const DoorSighting& s) {
  Eigen::Vector2d l = s.left, r = s.right;
  if (count_ > 0) {
    if ((0.5 * (l + r) - centre()).norm() > gate_m_) return false;
    if (std::abs((r - l).norm() - width()) > width_gate_m_) return false;
    // Edges named from the viewpoint: match them to ours by position.
    if ((l - left_).norm() + (r - right_).norm() > (l - right_).norm() + (r - left_).norm()) {
      std::swap(l, r);
    }
  }
  const double w = 1.0 / (std::min(count_, kMaxWeight - 1) + 1);
  left_ += w * (l - left_);
  right_ += w * (r - right_);
  confidence_ += w * (s.confidence - confidence_);
  last_seen_ = s.stamp;
  ++count_;
  return true;
}

Eigen::Vector2d DoorEstimate::AxisFrom(const Eigen::Vector2d& from) const {
  const Eigen::Vector2d along = right_ - left_;
  Eigen::Vector2d n(-along.y(), along.x());
  n.normalize();
  return n.dot(centre() - from) >= 0 ? n : Eigen::Vector2d(-n);
}

}  // namespace autochair::nav::doors
