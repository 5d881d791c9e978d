#pragma once

#include <string>

#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::hw::openni2 {

// The OpenNI2 camera (Asus Xtion, PrimeSense Carmine, Orbbec Astra, Kinect v1 through
// libfreenect's OpenNI2 driver): config section `devices.openni2` (hw/README.md).
struct OpenNi2CameraOptions {
  std::string uri;               // the device's OpenNI2 URI; "" = the first device found
  int width = 640;               // depth stream width, pixels (frames are delivered at this size)
  int height = 480;              // depth stream height, pixels
  int fps = 30;                  // device stream rate, frames/s (the tick takes the newest)
  bool mirror = false;           // flip left-right although the driver says it does not mirror
  bool registration = true;      // colour registered to depth by the device; false: depth only
  double reconnect_s = 2.0;      // while the camera is missing, try opening it this often, s
  double frame_timeout_s = 1.0;  // no valid frame for this long while streaming: reopen, s
  double min_range = 0.5;        // nearest depth the stack trusts, m
  double max_range = 4.5;  // farthest depth the stack trusts, m (structured light: noisy beyond)

  template <class V>
  void VisitFields(V& v) {
    v.Field("uri", uri,
            "OpenNI2 URI of the device (NiViewer2 and the log show it, e.g. \"1d27/0601@2/5\"); "
            "empty: the first device found");
    v.Field("width", width, "depth stream width, pixels", nav::Range{80, 2048});
    v.Field("height", height, "depth stream height, pixels", nav::Range{60, 2048});
    v.Field("fps", fps, "device stream rate, frames/s (the tick takes the newest frame)",
            nav::Range{1, 120});
    v.Field("mirror", mirror,
            "flip images left-right although the driver reports them unmirrored (drivers that "
            "ignore the mirroring setting)");
    v.Field("registration", registration,
            "colour registered to depth by the device (depth-to-colour registration); false: "
            "frames carry depth only");
    v.Field("reconnect_s", reconnect_s,
            "while the camera is missing or unplugged, how often opening it is tried, s",
            nav::Range{0.1, 60});
    v.Field("frame_timeout_s", frame_timeout_s,
            "while streaming, no valid frame for this long closes and reopens the camera, s",
            nav::Range{0.1, 30});
    v.Field("min_range", min_range, "nearest valid depth, m", nav::Range{0.05, 10});
    v.Field("max_range", max_range, "farthest valid depth, m", nav::Range{0.1, 20});
  }
  nav::Status Validate() const;
};

// Whether this build has the OpenNI2 device layer (libopenni2-dev was found at configure time).
// Without it camera "openni2" is refused when the config is loaded.
bool OpenNi2Available();

}  // namespace autochair::hw::openni2
