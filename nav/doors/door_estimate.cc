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
  // Axes are lines: each one is taken in the sense of the mean so far, square when it has none.
  Eigen::Vector2d axis = s.axis;
  if (axis.squaredNorm() < 1e-12) {
    const Eigen::Vector2d along = s.right - s.left;
    axis = Eigen::Vector2d(-along.y(), along.x());
  }
  axis.normalize();
  if (count_ > 0 && axis.dot(axis_sum_) < 0) axis = -axis;
  axis_sum_ = count_ == 0 ? axis : Eigen::Vector2d(axis_sum_ + w * (axis - axis_sum_));
  const double passage = s.passage_width > 0 ? s.passage_width : (s.right - s.left).norm();
  passage_width_ = count_ == 0 ? passage : passage_width_ + w * (passage - passage_width_);
  last_seen_ = s.stamp;
  ++count_;
  return true;
}

Eigen::Vector2d DoorEstimate::AxisFrom(const Eigen::Vector2d& from) const {
  Eigen::Vector2d n = axis_sum_;
  if (n.squaredNorm() < 1e-12) {
    const Eigen::Vector2d along = right_ - left_;
    n = Eigen::Vector2d(-along.y(), along.x());
  }
  n.normalize();
  // The sense: away from `from`, judged square to the edges (an axis along a leaning leaf may
  // point past a chair standing well to one side).
  const Eigen::Vector2d along = right_ - left_;
  const Eigen::Vector2d square(-along.y(), along.x());
  const double side = square.dot(centre() - from);
  return (n.dot(square) >= 0) == (side >= 0) ? n : Eigen::Vector2d(-n);
}

}  // namespace autochair::nav::doors
