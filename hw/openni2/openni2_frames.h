#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "hw/openni2/device_clock.h"
#include "nav/core/camera_model.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"
#include "nav/core/time.h"

// Device frames (as OpenNI2 drivers hand them over) to the stack's nav::RgbdFrame. Pure code:
// no OpenNI header, so it is tested on recorded frames without a camera or the library.
namespace autochair::hw::openni2 {

// Pixel formats OpenNI2 drivers deliver (openni::PixelFormat); only the first three convert.
enum class PixelFormat {
  kDepth1mm,    // uint16 depth, millimetres, 0 = no return
  kDepth100um,  // uint16 depth, 100 micrometres (0.1 mm), 0 = no return
  kRgb888,      // 8-bit R G B
  kShift92,     // raw disparity (Kinect/PrimeSense "shift" formats)
  kShift93,
  kYuv422,
  kYuyv,
  kGray8,
  kGray16,
  kJpeg,
  kUnknown,
};
std::string_view ToString(PixelFormat format);
// Bytes per pixel of the format; 0 for compressed or unknown formats.
int BytesPerPixel(PixelFormat format);

// One image as the driver hands it over: a view of the driver's buffer, valid only while the
// caller holds the frame.
struct DeviceImage {
  int width = 0;         // pixels
  int height = 0;        // pixels
  int stride_bytes = 0;  // from one row to the next; 0 = packed rows (width * bytes per pixel)
  PixelFormat format = PixelFormat::kUnknown;
  const std::uint8_t* data = nullptr;  // row-major from the top, little-endian uint16 for depth
  std::size_t size_bytes = 0;          // bytes available at `data`
  std::uint64_t timestamp_us = 0;      // device clock, microseconds
  bool mirrored = false;               // the driver says it mirrored the image left-right
};

// A depth image, with the colour image the device registered to it when colour runs.
struct DeviceFrame {
  DeviceImage depth;
  std::optional<DeviceImage> color;
};

// A stream's field of view as the driver reports it (VideoStream::get*FieldOfView), radians.
struct FieldOfView {
  double horizontal_rad = 0.0;
  double vertical_rad = 0.0;
};

// Pinhole intrinsics of a width x height image spanning `fov`: fx = w / 2 / tan(hfov / 2),
// fy = h / 2 / tan(vfov / 2), principal point at the image centre ((w - 1) / 2, (h - 1) / 2,
// pixel-centre coordinates as everywhere in the stack). A field of view outside (0, 180)
// degrees is an error ("camera_fov"): the driver reported nonsense.
nav::Result<nav::CameraIntrinsics> IntrinsicsFromFov(int width, int height, FieldOfView fov,
                                                     double min_range, double max_range);

// The part of a colour image of another aspect ratio that covers the depth image after
// registration: the full width and the top rows of a taller image (PrimeSense's SXGA mode,
// 1280 x 1024 = 5:4, is the 4:3 VGA view extended downwards), the full height and the centre
// columns of a wider one.
struct ColorCrop {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};
ColorCrop RegistrationCrop(int color_width, int color_height, int depth_width, int depth_height);
// The field of view of `crop` inside a `width` x `height` image spanning `fov`.
FieldOfView CroppedFov(FieldOfView fov, int width, int height, const ColorCrop& crop);

// What a frame must look like, fixed when the device is opened.
struct ConversionSpec {
  int width = 640;                   // the depth size asked for, pixels
  int height = 480;                  // pixels
  nav::CameraIntrinsics intrinsics;  // of the delivered images (width x height)
  bool flip = false;  // flip left-right on top of what the driver says (option "mirror")
};

// Depth pixels beyond this are not a measurement: no OpenNI2 camera ranges past ~10 m.
constexpr std::uint16_t kMaxPlausibleDepthMm = 15000;
// A depth frame with more of its returns beyond kMaxPlausibleDepthMm is garbage.
constexpr double kMaxImplausibleFraction = 0.5;

// Converts one device frame (stamp and sequence left at zero): depth to millimetres (100 um
// units rounded), images flipped when mirrored (the driver's flag XOR spec.flip), colour of
// another size cropped to the depth's aspect (RegistrationCrop) and resized with OpenCV.
// Typed errors, with a message for /readyz:
//   camera_frame_size       "wrong frame size 320x240, expected 640x480"
//   camera_frame_format     "depth stream delivers YUV422, expected 1 mm or 100 um depth"
//   camera_frame_truncated  a buffer shorter than its rows, or rows shorter than a pixel row
//   camera_frame_empty      every depth pixel 0 (projector off or covered, stream starting)
//   camera_frame_garbage    most returns beyond any real range, or one value in every pixel
nav::Result<nav::RgbdFrame> ConvertDeviceFrame(const DeviceFrame& frame,
                                               const ConversionSpec& spec);

// ConvertDeviceFrame plus the timestamps: each valid frame is stamped on the stack's clock
// through a DeviceClock; a frame whose device timestamp repeats the previous one's is refused
// ("camera_frame_repeat") so the same capture is never delivered twice.
class FrameConverter {
 public:
  explicit FrameConverter(ConversionSpec spec) : spec_(std::move(spec)) {}
  // `arrival`: when the host read the frame, on the stack's clock.
  nav::Result<nav::RgbdFrame> Convert(const DeviceFrame& frame, nav::Time arrival);

  const ConversionSpec& spec() const { return spec_; }
  const DeviceClock& clock() const { return clock_; }
  // The newest clock resync's reason ("" when none yet).
  const std::string& last_resync() const { return last_resync_; }

 private:
  ConversionSpec spec_;
  DeviceClock clock_;
  std::string last_resync_;
};

}  // namespace autochair::hw::openni2
