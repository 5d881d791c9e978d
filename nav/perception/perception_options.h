#pragma once

#include "nav/core/options.h"

namespace autochair::nav::perception {

// The low-level pipeline's settings. Defaults are the paper's (decimation 4, 5 cm voxels, 20°
// ground normal threshold, 10 cm ground centroid) plus the drop-off and scan settings.
struct PerceptionOptions {
  int decimation = 4;        // pixel count divided by 1, 2 or 4: 512x424, 512x212, 256x212
  double voxel_size = 0.05;  // voxel filter edge, m
  double min_range = 0.5;    // nearest depth used, m
  double max_range = 4.5;    // farthest depth used, m
  double normal_threshold_deg = 20.0;  // a normal further than this from up is an obstacle
  double ground_centroid_max = 0.10;   // planar surfaces with a centroid below this are ground, m
  double max_obstacle_height = 1.5;    // points above this (the chair's height) are ignored, m
  double max_step_down = 0.03;         // floor lower than this below 0 is a drop-off, m
  double cell_size = 0.05;             // 2D obstacle cell size, m
  double scan_angle_increment_deg = 0.5;  // laser scan bin width, degrees
  double scan_range_max = 4.5;            // farthest scan range reported, m
  double max_frame_age_s = 0.3;           // an older frame is stale and refused, s
  int min_obstacle_support = 3;           // obstacle pixels a 2D cell needs to count (speckles)

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("decimation", decimation,
            "divide the pixel count by this: 1 = every pixel, 2 = every other row, 4 = every "
            "other row and column",
            {1, 2, 4});
    v.Field("voxel_size", voxel_size, "voxel filter edge, m", Range{0.005, 0.5});
    v.Field("min_range", min_range, "nearest depth used, m", Range{0.1, 10});
    v.Field("max_range", max_range, "farthest depth used, m", Range{0.2, 20});
    v.Field("normal_threshold_deg", normal_threshold_deg,
            "normals further than this from up are obstacles, degrees", Range{1, 89});
    v.Field("ground_centroid_max", ground_centroid_max,
            "planar surfaces with a centroid below this are ground, m", Range{0.0, 0.5});
    v.Field("max_obstacle_height", max_obstacle_height, "points above this are ignored, m",
            Range{0.2, 3.0});
    v.Field("max_step_down", max_step_down, "floor lower than this is a drop-off, m",
            Range{0.005, 0.5});
    v.Field("cell_size", cell_size, "2D obstacle cell size, m", Range{0.01, 0.5});
    v.Field("scan_angle_increment_deg", scan_angle_increment_deg, "scan bin width, degrees",
            Range{0.05, 10});
    v.Field("scan_range_max", scan_range_max, "farthest scan range, m", Range{0.5, 20});
    v.Field("max_frame_age_s", max_frame_age_s, "older frames are stale, s", Range{0.01, 5});
    v.Field("min_obstacle_support", min_obstacle_support,
            "obstacle pixels a 2D cell needs to count (1 = no speckle filter)", Range{1, 50});
  }
  Status Validate() const {
    if (min_range >= max_range) return Status::Error("invalid_config", "min_range >= max_range");
    return Status::Ok();
  }
};

// Pixel strides of a decimation (1, 2 or 4): 4 keeps every other row and column (512 x 424 ->
// 256 x 212), 2 every other row, 1 every pixel.
struct PixelStrides {
  int x = 1;
  int y = 1;
};
constexpr PixelStrides StridesFor(int decimation) {
  return decimation >= 4   ? PixelStrides{2, 2}
         : decimation == 2 ? PixelStrides{1, 2}
                           : PixelStrides{1, 1};
}

}  // namespace autochair::nav::perception
