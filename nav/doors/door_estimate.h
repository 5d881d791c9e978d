#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "nav/core/time.h"

namespace autochair::nav::doors {

// One door seen in one frame, in the map frame (metres).
struct DoorSighting {
  Eigen::Vector2d left = Eigen::Vector2d::Zero();  // edges of the clear opening at floor level
  Eigen::Vector2d right = Eigen::Vector2d::Zero();
  double confidence = 0.0;  // the detector's, 0..1
  Time stamp{};
  // The straight way through (the detector's Door::axis), unit; zero: square to the edges.
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();
  double passage_width = 0.0;  // m, the width of that straight passage; 0: the clear width
};

// The door a traversal goes through, refined as the chair gets nearer: the first sighting
// starts it, later ones of the same opening (centre within gate_m, width within width_gate_m)
// are averaged in; others (the next door along, a shelf) are refused.
class DoorEstimate {
 public:
  explicit DoorEstimate(double gate_m = 0.35, double width_gate_m = 0.15)
      : gate_m_(gate_m), width_gate_m_(width_gate_m) {}

  // True when the sighting was taken in.
  bool Add(const DoorSighting& s);
  void Clear() { count_ = 0; }

  bool valid() const { return count_ > 0; }
  int sightings() const { return count_; }
  const Eigen::Vector2d& left() const { return left_; }
  const Eigen::Vector2d& right() const { return right_; }
  Eigen::Vector2d centre() const { return 0.5 * (left_ + right_); }
  double width() const { return (right_ - left_).norm(); }
  double confidence() const { return confidence_; }
  Time last_seen() const { return last_seen_; }
  // The straight way through the opening pointing away from `from`, unit: square to the edges,
  // or along a leaf leaning over the opening when the sightings say so (their mean axis).
  Eigen::Vector2d AxisFrom(const Eigen::Vector2d& from) const;
  // The width of the straight passage along that axis, m (the clear width when square).
  double passage_width() const { return std::min(passage_width_, width()); }

 private:
  double gate_m_;
  double width_gate_m_;
  Eigen::Vector2d left_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_ = Eigen::Vector2d::Zero();
  double confidence_ = 0.0;
  Eigen::Vector2d axis_sum_ = Eigen::Vector2d::Zero();  // weighted sum of the sightings' axes
  double passage_width_ = 0.0;
  Time last_seen_{};
  int count_ = 0;
};

}  // namespace autochair::nav::doors
