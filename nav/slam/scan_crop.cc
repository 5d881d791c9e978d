#include "nav/slam/scan_crop.h"

#include <cmath>
#include <limits>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {

Status ScanCropOptions::Validate() const { return CheckOptionRanges(*this); }

RangeScan CropScan(const RangeScan& scan, const ScanCropOptions& options) {
  RangeScan out;
  out.angle_increment = scan.angle_increment;
  out.stamp_s = scan.stamp_s;
  // A hair of slack so that a beam exactly at the edge (e.g. 35.0 deg) is kept.
  const double half = DegToRad(options.half_fov_deg) + 1e-9;
  bool first = true;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    if (std::abs(a) > half) continue;
    if (first) {
      out.angle_min = a;
      first = false;
    }
    const float r = scan.ranges[i];
    out.ranges.push_back(
        std::isfinite(r) && r > options.max_range_m ? std::numeric_limits<float>::infinity() : r);
  }
  return out;
}

}  // namespace autochair::nav::slam
