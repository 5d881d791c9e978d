#include "hw/openni2/openni2_options.h"

namespace autochair::hw::openni2 {

nav::Status OpenNi2CameraOptions::Validate() const {
  if (min_range >= max_range) {
    return nav::Status::Error("invalid_config", "min_range must be below max_range");
  }
  // Two frame periods at least, or one late frame would reopen a healthy camera.
  if (frame_timeout_s < 2.0 / fps) {
    return nav::Status::Error("invalid_config",
                              "frame_timeout_s must be at least two frame periods (2 / fps = " +
                                  std::to_string(2.0 / fps) + " s)");
  }
  return nav::Status::Ok();
}

}  // namespace autochair::hw::openni2
