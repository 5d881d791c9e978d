#include "hw/openni2/openni2_camera.h"
#include "nav/core/clock.h"

namespace autochair::hw::openni2 {

nav::Result<std::unique_ptr<CameraInterface>> OpenOpenNi2Camera(
    const OpenNi2CameraOptions& options) {
  if (nav::Status s = options.Validate(); !s.ok()) return s;
  auto backend = MakeOpenNi2Backend();
  if (!backend.ok()) return backend.status();
  // The real-time runner's clock: steady wall time (nav::WallClock), the same for every copy.
  static const nav::WallClock clock;
  return std::unique_ptr<CameraInterface>(
      new OpenNi2Camera(options, std::move(backend).value(), clock));
}

}  // namespace autochair::hw::openni2
