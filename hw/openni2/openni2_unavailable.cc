// The device layer of a build without OpenNI2 (libopenni2-dev was not found at configure time).
#include "hw/openni2/openni2_camera.h"

namespace autochair::hw::openni2 {

bool OpenNi2Available() { return false; }

nav::Result<std::unique_ptr<DeviceBackend>> MakeOpenNi2Backend() {
  return nav::Status::Error("camera_unavailable",
                            "camera \"openni2\": this autochair was built without OpenNI2 "
                            "(install libopenni2-dev, run deploy/setup, and rebuild)");
}

}  // namespace autochair::hw::openni2
