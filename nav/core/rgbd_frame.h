#pragma once

#include <cstdint>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/core/time.h"

namespace autochair::nav {

// One registered RGB-D frame as every camera (simulated, replayed, real) delivers it.
struct RgbdFrame {
  Time stamp{};                         // capture time
  std::uint64_t sequence = 0;           // frame counter of the camera, to spot repeats and gaps
  CameraIntrinsics intrinsics;          // of both images (the colour image is registered to depth)
  std::vector<std::uint16_t> depth_mm;  // width*height, row-major from the top; 0 = no return
  std::vector<std::uint8_t> rgb;        // width*height*3, R G B

  bool HasConsistentSize() const {
    const std::size_t n =
        static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
    return n > 0 && depth_mm.size() == n && (rgb.empty() || rgb.size() == 3 * n);
  }
};

}  // namespace autochair::nav
