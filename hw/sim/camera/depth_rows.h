#pragma once

#include <cstdint>
#include <vector>

#include "hw/sim/camera/pixel_random.h"
#include "hw/sim/camera/sensor_model.h"

namespace autochair::hw::sim {

// The second pass of the depth image: flying pixels, axial noise, the range limits and the
// millimetre encoding. Flying pixels need the sensed depths of the rows above and below, so
// this runs one row behind the ray casting over a ring of three rows, not over whole-frame
// buffers.
//
// For each pixel the ray casting writes two depths (optical z, m; 0 = none):
//   sensed:   the surface the sensor sees (glass resolved, before dropout), to find edges;
//   returned: what comes back after dropout and multipath.
class DepthRows {
 public:
  struct Model {
    int width = 0;
    int height = 0;
    double min_range = 0.5;  // m
    double max_range = 4.5;  // m
    bool noise = true;
    bool flying_pixels = true;
    FlyingPixelModel flying;
  };

  // Writes into depth_mm (width * height, row-major, zero-initialised).
  DepthRows(const Model& model, const PixelRandom& rng, std::uint16_t* depth_mm);

  // Row v's two buffers, zeroed, for the ray casting to fill.
  float* StartSensed(int v);
  float* StartReturned(int v);

  // Encodes row v; rows v - 1 and v + 1 must have been filled (or lie outside the image).
  void Finish(int v);

 private:
  // Rows of `sensed` carry a zero on either side, and a zero row stands for the rows beyond
  // the image, so the edge search needs no bounds checks (zero means no neighbour).
  float* SensedRow(int v);
  float* ReturnedRow(int v);

  Model model_;
  const PixelRandom& rng_;
  std::uint16_t* depth_mm_;
  const float* normal_table_;
  std::size_t stride_;
  std::vector<float> sensed_;    // three ring rows, then the zero row
  std::vector<float> returned_;  // three ring rows
  std::vector<float> jump_;      // one row's largest jump to a neighbour
  std::vector<double> z_;        // one row's returned depths with flying pixels, m
  std::vector<double> noise_;    // one row's standard normal draws
};

}  // namespace autochair::hw::sim
