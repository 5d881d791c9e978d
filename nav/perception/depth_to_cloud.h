#pragma once

#include <cstdint>

#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"
#include "nav/perception/depth_rays.h"
#include "nav/perception/organized_cloud.h"

namespace autochair::nav::perception {

// Step 1: back-projects the decimated pixels (StridesFor) of the frame's depth image into the base
// frame. Depths outside [min_range, max_range] (metres along the optical axis, the quantity the
// camera measures and its noise grows with) give NaN points.
// Fails with "frame_size_mismatch" when the image is not the size the rays were made for, and
// "no_valid_depth" when no pixel has a usable depth (the caller must treat the view as unknown).
// Pixels lying between their two neighbours across a depth edge (in either image axis, at full
// resolution) are dropped as mixed "flying" pixels, which time-of-flight cameras return where
// a foreground edge meets the background: they would float as phantom obstacles.
Result<OrganizedCloud> DepthToCloud(const RgbdFrame& frame, const DepthRays& rays, double min_range,
                                    double max_range);

// The same into `cloud`, reusing its buffers (a stream of frames allocates nothing). On failure
// `cloud` holds no usable points.
Status DepthToCloud(const RgbdFrame& frame, const DepthRays& rays, double min_range,
                    double max_range, OrganizedCloud& cloud);

// Whether pixel (x, y) of a full-resolution depth image (mm, 0 = none) is a mixed pixel: it lies
// between its left and right (or upper and lower) neighbours with a jump of more than
// max(5 cm, 3% of its depth) to each, or stands apart from both and lies between the pixels two
// out (both edge pixels mixed).
bool IsFlyingPixel(const std::uint16_t* depth_mm, int width, int height, int x, int y);

}  // namespace autochair::nav::perception
