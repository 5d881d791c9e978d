#pragma once

#include <functional>
#include <string>

#include "hw/openni2/openni2_frames.h"
#include "hw/openni2/openni2_options.h"
#include "nav/core/status.h"
#include "nav/core/time.h"

namespace autochair::hw::openni2 {

// What an opened device streams, for the conversion and the log.
struct StreamSetup {
  std::string uri;   // the device opened
  std::string name;  // vendor and model, for the log ("PrimeSense PS1080")
  int width = 0;     // depth stream, pixels
  int height = 0;    // pixels
  int fps = 0;       // frames/s
  PixelFormat depth_format = PixelFormat::kDepth1mm;
  bool color = false;    // a colour stream registered to depth runs
  int color_width = 0;   // pixels
  int color_height = 0;  // pixels
  // Of the viewpoint the depth image is in: the colour camera's when registered (the device
  // reprojects depth into it), the depth camera's otherwise. Cropped to the delivered image.
  FieldOfView fov;
  std::string note;  // a limitation worth showing in the status ("colour off: ...")
};

// The device layer the camera runs on: OpenNI2 (openni2_device.cc) or a fake in tests. Only
// the camera's worker thread calls it, so calls may block; none may block forever.
class DeviceBackend {
 public:
  virtual ~DeviceBackend() = default;
  // Opens the device and starts its streams as `options` ask (the mode matching width,
  // height and fps; registration and depth-colour sync when asked and supported). May take
  // seconds on USB. Typed errors: "camera_not_found" (no device, or none with that URI),
  // "camera_open_failed" (found but not usable: permissions, busy), "camera_mode" (no such
  // mode), "camera_fov".
  virtual nav::Result<StreamSetup> Open(const OpenNi2CameraOptions& options) = 0;
  // Waits at most `timeout` for the next depth frame and hands it (with the newest colour
  // frame when colour runs) to `sink` while its buffers are valid. Returns false when no frame
  // came in time; an error when the stream failed ("camera_unplugged" when the device is gone).
  virtual nav::Result<bool> ReadFrame(nav::Duration timeout,
                                      const std::function<void(const DeviceFrame&)>& sink) = 0;
  // True once the driver reported the opened device unplugged (until the next Open).
  virtual bool Disconnected() const = 0;
  // Stops the streams and closes the device; nothing when closed.
  virtual void Close() = 0;
};

}  // namespace autochair::hw::openni2
