#pragma once

#include <deque>
#include <optional>

#include "nav/core/pose2.h"
#include "nav/core/stamped.h"
#include "nav/core/time.h"

namespace autochair::server {

// Recent poses by stamp, to place a camera frame where the chair was when it was taken rather
// than where it is when the frame is processed (turning at 1 rad/s, 0.1 s is 6°).
class PoseHistory {
 public:
  // keep_s: how far back poses are kept; extrapolate_s: how much newer than the newest pose a
  // query may be and still get it.
  PoseHistory(double keep_s, double extrapolate_s)
      : keep_s_(keep_s), extrapolate_s_(extrapolate_s) {}

  // Adds a pose newer than the newest (older or equal stamps are ignored).
  void Add(const nav::Stamped<nav::Pose2>& pose);
  // The pose at `stamp`, interpolated between the two around it; nullopt when older than the
  // history or too far past its newest.
  std::optional<nav::Pose2> At(nav::Time stamp) const;
  bool empty() const { return poses_.empty(); }

 private:
  double keep_s_;
  double extrapolate_s_;
  std::deque<nav::Stamped<nav::Pose2>> poses_;
};

}  // namespace autochair::server
