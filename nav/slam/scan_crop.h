#pragma once

#include "nav/core/options.h"
#include "nav/core/status.h"
#include "nav/slam/range_scan.h"

namespace autochair::nav::slam {

// A camera-like view of a laser scan: the RGB-D camera sees +-35 deg and 4.5 m (issue 9).
struct ScanCropOptions {
  double half_fov_deg = 35.0;  // beams farther than this from straight ahead are dropped, deg
  double max_range_m = 4.5;    // returns beyond this become "no return", m

  template <class V>
  void VisitFields(V& v) {
    v.Field("half_fov_deg", half_fov_deg, "half the kept field of view, deg", Range{1, 180});
    v.Field("max_range_m", max_range_m, "farthest kept return, m", Range{0.1, 100});
  }
  Status Validate() const;
};

// The beams within +-half_fov_deg of the x axis (angle_min moves accordingly); ranges beyond
// max_range_m become +infinity (no return within the camera's reach).
RangeScan CropScan(const RangeScan& scan, const ScanCropOptions& options);

}  // namespace autochair::nav::slam
