#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "nav/core/chair_model.h"
#include "nav/core/status.h"
#include "nav/doors/door_options.h"
#include "nav/doors/door_types.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::doors {

// The paper's doorway detector on a 3D obstacle cloud, independent of any map:
//   1. RANSAC finds the most prominent vertical plane (the wall); its midsection band
//      (band_min_z..band_max_z) is kept, away from clutter near the floor;
//   2. Euclidean clustering splits the band into wall segments; pairs of segments of one wall
//      are single-plane candidates, segments of this wall and of an earlier, intersecting one
//      are double-plane candidates (a leaf hinged at the planes' intersection);
//   3. each candidate is validated: nothing hides or stands in the opening, no header lower
//      than min_header_height, wide enough for the chair;
//   4. the wall is removed and the next one searched, up to max_walls or until fewer than
//      min_remaining_points remain.
// Plane and cluster search run on a voxel grid (voxel_leaf); edges and checks use every point.
//
// Failures: "invalid_config", "too_few_points" (nothing to search), "no_wall" (no vertical
// plane), and when walls were found but no door, the reason of the most door-like candidate:
// "too_narrow" (for this chair), "low_header", "blocked" (something stands in the opening), or
// "no_door" (no candidate, or only gaps that may be shadows of nearer objects).
class DoorDetector {
 public:
  explicit DoorDetector(DoorOptions options = {}, const ChairModel& chair = {});

  // Ok, or why every Detect call fails.
  const Status& status() const { return status_; }
  const DoorOptions& options() const { return options_; }
  // Narrowest acceptable opening: the chair's width plus width_margin, m.
  float min_width() const { return min_width_; }

  // Every door found, one per opening, nearest the request's viewpoint first; never empty when
  // ok. Points in a frame with z up (the base frame); non-finite points are ignored.
  Result<std::vector<Door>> Detect(std::span<const Eigen::Vector3f> points,
                                   const DetectRequest& request = {}) const;
  // The obstacle points of a perception frame (obstacles, and those above the chair's height,
  // which headers are made of); ground and drop-offs are not walls.
  Result<std::vector<Door>> Detect(const perception::LabeledCloud& cloud,
                                   const DetectRequest& request = {}) const;

 private:
  DoorOptions options_;
  float min_width_ = 0.0f;
  Status status_;
};

}  // namespace autochair::nav::doors
