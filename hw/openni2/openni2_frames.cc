#include "hw/openni2/openni2_frames.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace autochair::hw::openni2 {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Checks that `image` holds width x height pixels of `bpp` bytes; returns the row stride.
nav::Result<std::size_t> CheckBuffer(const DeviceImage& image, int bpp, const char* what) {
  const std::size_t row = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(bpp);
  const std::size_t stride =
      image.stride_bytes > 0 ? static_cast<std::size_t>(image.stride_bytes) : row;
  if (stride < row) {
    return nav::Status::Error("camera_frame_truncated",
                              std::string(what) + " row stride " + std::to_string(stride) +
                                  " bytes is shorter than a " + std::to_string(image.width) +
                                  "-pixel row (" + std::to_string(row) + " bytes)");
  }
  const std::size_t need = stride * static_cast<std::size_t>(image.height - 1) + row;
  if (image.data == nullptr || image.size_bytes < need) {
    return nav::Status::Error(
        "camera_frame_truncated",
        std::string(what) + " frame has " + std::to_string(image.data ? image.size_bytes : 0) +
            " bytes, expected " + std::to_string(need) + " for " + Size(image.width, image.height));
  }
  return stride;
}

std::uint16_t ReadU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));  // little-endian, as USB delivers
}

nav::Result<std::vector<std::uint16_t>> ConvertDepth(const DeviceImage& d, bool flip) {
  auto stride = CheckBuffer(d, 2, "depth");
  if (!stride.ok()) return stride.status();
  const int w = d.width, h = d.height;
  std::vector<std::uint16_t> out(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::size_t returns = 0, implausible = 0;
  std::uint16_t lo = 0xFFFF, hi = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = d.data + *stride * static_cast<std::size_t>(y);
    std::uint16_t* dst = out.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      std::uint16_t v = ReadU16(row + 2 * x);
      if (d.format == PixelFormat::kDepth100um) v = static_cast<std::uint16_t>((v + 5u) / 10u);
      dst[flip ? w - 1 - x : x] = v;
      if (v != 0) {
        ++returns;
        implausible += v > kMaxPlausibleDepthMm;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (returns == 0) {
    return nav::Status::Error("camera_frame_empty",
                              "depth frame is all zero (no returns): the projector is off or "
                              "covered, or the stream is not running yet");
  }
  if (static_cast<double>(implausible) > kMaxImplausibleFraction * static_cast<double>(returns)) {
    return nav::Status::Error(
        "camera_frame_garbage",
        "depth frame is garbage: " + std::to_string(100 * implausible / returns) +
            "% of its returns lie beyond " + std::to_string(kMaxPlausibleDepthMm / 1000) + " m");
  }
  // Real scenes are never flat to the millimetre across a whole frame of some size.
  if (lo == hi && returns >= 64) {
    return nav::Status::Error(
        "camera_frame_garbage",
        "depth frame is garbage: every return reads " + std::to_string(lo) + " mm");
  }
  return out;
}

nav::Result<std::vector<std::uint8_t>> ConvertColor(const DeviceImage& c, int w, int h, bool flip) {
  if (c.format != PixelFormat::kRgb888) {
    return nav::Status::Error(
        "camera_frame_format",
        "colour stream delivers " + std::string(ToString(c.format)) + ", expected RGB888");
  }
  if (c.width <= 0 || c.height <= 0) {
    return nav::Status::Error("camera_frame_size",
                              "colour frame has no pixels (" + Size(c.width, c.height) + ")");
  }
  auto stride = CheckBuffer(c, 3, "colour");
  if (!stride.ok()) return stride.status();
  // A view of the driver's buffer (OpenCV does not write through it).
  const cv::Mat full(c.height, c.width, CV_8UC3, const_cast<std::uint8_t*>(c.data), *stride);
  cv::Mat registered;
  if (c.width == w && c.height == h) {
    registered = full;
  } else {
    const ColorCrop crop = RegistrationCrop(c.width, c.height, w, h);
    const cv::Mat part = full(cv::Rect(crop.x, crop.y, crop.width, crop.height));
    // Area averaging when shrinking (no aliasing), bilinear when enlarging.
    const int interpolation = crop.width > w ? cv::INTER_AREA : cv::INTER_LINEAR;
    cv::resize(part, registered, cv::Size(w, h), 0, 0, interpolation);
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = registered.ptr<std::uint8_t>(y);
    std::uint8_t* dst = out.data() + static_cast<std::size_t>(y) * w * 3;
    if (!flip) {
      std::memcpy(dst, src, static_cast<std::size_t>(w) * 3);
    } else {
      for (int x = 0; x < w; ++x) std::memcpy(dst + 3 * (w - 1 - x), src + 3 * x, 3);
    }
  }
  return out;
}

}  // namespace

std::string_view ToString(PixelFormat format) {
  switch (format) {
    case PixelFormat::kDepth1mm:
      return "1 mm depth";
    case PixelFormat::kDepth100um:
      return "100 um depth";
    case PixelFormat::kRgb888:
      return "RGB888";
    case PixelFormat::kShift92:
      return "shift 9.2 disparity";
    case PixelFormat::kShift93:
      return "shift 9.3 disparity";
    case PixelFormat::kYuv422:
      return "YUV422";
    case PixelFormat::kYuyv:
      return "YUYV";
    case PixelFormat::kGray8:
      return "GRAY8";
    case PixelFormat::kGray16:
      return "GRAY16";
    case PixelFormat::kJpeg:
      return "JPEG";
    case PixelFormat::kUnknown:
      break;
  }
  return "an unknown pixel format";
}

int BytesPerPixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::kDepth1mm:
    case PixelFormat::kDepth100um:
    case PixelFormat::kShift92:
    case PixelFormat::kShift93:
    case PixelFormat::kGray16:
    case PixelFormat::kYuv422:
    case PixelFormat::kYuyv:
      return 2;
    case PixelFormat::kRgb888:
      return 3;
    case PixelFormat::kGray8:
      return 1;
    case PixelFormat::kJpeg:
    case PixelFormat::kUnknown:
      break;
  }
  return 0;
}

nav::Result<nav::CameraIntrinsics> IntrinsicsFromFov(int width, int height, FieldOfView fov,
                                                     double min_range, double max_range) {
  auto valid = [](double a) { return std::isfinite(a) && a > 0.0 && a < kPi; };
  if (!valid(fov.horizontal_rad) || !valid(fov.vertical_rad)) {
    return nav::Status::Error("camera_fov",
                              "the driver reports a field of view of " +
                                  std::to_string(fov.horizontal_rad * 180.0 / kPi) + " x " +
                                  std::to_string(fov.vertical_rad * 180.0 / kPi) + " degrees");
  }
  if (width <= 0 || height <= 0) {
    return nav::Status::Error("camera_fov", "image of " + Size(width, height) + " pixels");
  }
  nav::CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = width / 2.0 / std::tan(fov.horizontal_rad / 2.0);
  k.fy = height / 2.0 / std::tan(fov.vertical_rad / 2.0);
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  k.min_range = min_range;
  k.max_range = max_range;
  return k;
}

ColorCrop RegistrationCrop(int color_width, int color_height, int depth_width, int depth_height) {
  ColorCrop crop{0, 0, color_width, color_height};
  // Compare aspects exactly in integers: cw / ch against dw / dh.
  const long long lhs = static_cast<long long>(color_width) * depth_height;
  const long long rhs = static_cast<long long>(depth_width) * color_height;
  if (lhs < rhs) {  // taller: keep the top rows
    crop.height = static_cast<int>(
        std::lround(static_cast<double>(color_width) * depth_height / depth_width));
    crop.height = std::clamp(crop.height, 1, color_height);
  } else if (lhs > rhs) {  // wider: keep the centre columns
    crop.width = static_cast<int>(
        std::lround(static_cast<double>(color_height) * depth_width / depth_height));
    crop.width = std::clamp(crop.width, 1, color_width);
    crop.x = (color_width - crop.width) / 2;
  }
  return crop;
}

FieldOfView CroppedFov(FieldOfView fov, int width, int height, const ColorCrop& crop) {
  // Tangents scale with the kept fraction (exact for a crop centred on the optical axis).
  FieldOfView out;
  out.horizontal_rad =
      2.0 * std::atan(std::tan(fov.horizontal_rad / 2.0) * crop.width / std::max(width, 1));
  out.vertical_rad =
      2.0 * std::atan(std::tan(fov.vertical_rad / 2.0) * crop.height / std::max(height, 1));
  return out;
}

nav::Result<nav::RgbdFrame> ConvertDeviceFrame(const DeviceFrame& frame,
                                               const ConversionSpec& spec) {
  const DeviceImage& d = frame.depth;
  if (d.format != PixelFormat::kDepth1mm && d.format != PixelFormat::kDepth100um) {
    return nav::Status::Error("camera_frame_format", "depth stream delivers " +
                                                         std::string(ToString(d.format)) +
                                                         ", expected 1 mm or 100 um depth");
  }
  if (d.width != spec.width || d.height != spec.height) {
    return nav::Status::Error("camera_frame_size", "wrong frame size " + Size(d.width, d.height) +
                                                       ", expected " +
                                                       Size(spec.width, spec.height));
  }
  nav::RgbdFrame out;
  out.intrinsics = spec.intrinsics;
  out.intrinsics.width = spec.width;
  out.intrinsics.height = spec.height;
  auto depth = ConvertDepth(d, d.mirrored != spec.flip);
  if (!depth.ok()) return depth.status();
  out.depth_mm = std::move(depth).value();
  if (frame.color) {
    auto rgb =
        ConvertColor(*frame.color, spec.width, spec.height, frame.color->mirrored != spec.flip);
    if (!rgb.ok()) return rgb.status();
    out.rgb = std::move(rgb).value();
  }
  return out;
}

nav::Result<nav::RgbdFrame> FrameConverter::Convert(const DeviceFrame& frame, nav::Time arrival) {
  auto out = ConvertDeviceFrame(frame, spec_);
  if (!out.ok()) return out.status();
  if (clock_.last_device_us() && *clock_.last_device_us() == frame.depth.timestamp_us) {
    return nav::Status::Error("camera_frame_repeat",
                              "the driver delivered the frame of device time " +
                                  std::to_string(frame.depth.timestamp_us) + " us twice");
  }
  const DeviceClock::Mapping m = clock_.ToHost(frame.depth.timestamp_us, arrival);
  if (m.resynced) last_resync_ = m.reason;
  out->stamp = m.stamp;
  return out;
}

}  // namespace autochair::hw::openni2
