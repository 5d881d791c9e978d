// The device layer on OpenNI2's C++ API (libopenni2-dev). Built only when the library is found;
// openni2_unavailable.cc stands in otherwise. Everything but the disconnect callback runs on
// the camera's worker thread.
#include <OpenNI.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "hw/openni2/openni2_camera.h"
#include "nav/core/log.h"

namespace autochair::hw::openni2 {
namespace {

constexpr const char* kLogModule = "openni2";

PixelFormat FromOni(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM:
      return PixelFormat::kDepth1mm;
    case openni::PIXEL_FORMAT_DEPTH_100_UM:
      return PixelFormat::kDepth100um;
    case openni::PIXEL_FORMAT_RGB888:
      return PixelFormat::kRgb888;
    case openni::PIXEL_FORMAT_SHIFT_9_2:
      return PixelFormat::kShift92;
    case openni::PIXEL_FORMAT_SHIFT_9_3:
      return PixelFormat::kShift93;
    case openni::PIXEL_FORMAT_YUV422:
      return PixelFormat::kYuv422;
    case openni::PIXEL_FORMAT_YUYV:
      return PixelFormat::kYuyv;
    case openni::PIXEL_FORMAT_GRAY8:
      return PixelFormat::kGray8;
    case openni::PIXEL_FORMAT_GRAY16:
      return PixelFormat::kGray16;
    case openni::PIXEL_FORMAT_JPEG:
      return PixelFormat::kJpeg;
  }
  return PixelFormat::kUnknown;
}

std::string ModeText(const openni::VideoMode& m) {
  return std::to_string(m.getResolutionX()) + "x" + std::to_string(m.getResolutionY()) + "@" +
         std::to_string(m.getFps()) + " " + std::string(ToString(FromOni(m.getPixelFormat())));
}

std::string ModesText(const openni::Array<openni::VideoMode>& modes) {
  std::string out;
  for (int i = 0; i < modes.getSize(); ++i) out += (i ? ", " : "") + ModeText(modes[i]);
  return out.empty() ? "none" : out;
}

std::string OniError() {
  std::string e = openni::OpenNI::getExtendedError();
  // OpenNI's messages start with a tab and end with newlines.
  e.erase(std::remove(e.begin(), e.end(), '\t'), e.end());
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  std::replace(e.begin(), e.end(), '\n', ' ');
  return e.empty() ? "no reason given" : e;
}

DeviceImage View(const openni::VideoFrameRef& f, bool mirrored) {
  DeviceImage image;
  image.width = f.getWidth();
  image.height = f.getHeight();
  image.stride_bytes = f.getStrideInBytes();
  image.format = FromOni(f.getVideoMode().getPixelFormat());
  image.data = static_cast<const std::uint8_t*>(f.getData());
  image.size_bytes = static_cast<std::size_t>(std::max(f.getDataSize(), 0));
  image.timestamp_us = f.getTimestamp();
  image.mirrored = mirrored;
  return image;
}

class OpenNiDevice final : public DeviceBackend, public openni::OpenNI::DeviceDisconnectedListener {
 public:
  OpenNiDevice() { openni::OpenNI::addDeviceDisconnectedListener(this); }
  ~OpenNiDevice() override {
    Close();
    openni::OpenNI::removeDeviceDisconnectedListener(this);
    openni::OpenNI::shutdown();  // balances the factory's initialize
  }

  nav::Result<StreamSetup> Open(const OpenNi2CameraOptions& options) override;
  nav::Result<bool> ReadFrame(nav::Duration timeout,
                              const std::function<void(const DeviceFrame&)>& sink) override;
  bool Disconnected() const override { return disconnected_.load(); }
  void Close() override;

  // OpenNI's own thread.
  void onDeviceDisconnected(const openni::DeviceInfo* info) override {
    std::lock_guard<std::mutex> lock(uri_mutex_);
    if (info && open_uri_ == info->getUri()) disconnected_ = true;
  }

 private:
  nav::Result<openni::VideoMode> ChooseDepthMode(const OpenNi2CameraOptions& options);
  std::optional<openni::VideoMode> ChooseColorMode(const OpenNi2CameraOptions& options);
  nav::Status NotFound(const std::string& uri) const;

  openni::Device device_;
  openni::VideoStream depth_;
  openni::VideoStream color_;
  bool open_ = false;
  bool color_on_ = false;
  bool depth_mirrored_ = false;
  bool color_mirrored_ = false;
  std::int64_t frame_period_us_ = 33333;
  openni::VideoFrameRef color_frame_;  // the newest colour frame read
  std::mutex uri_mutex_;
  std::string open_uri_;  // guarded by uri_mutex_
  std::atomic<bool> disconnected_{false};
};

nav::Status OpenNiDevice::NotFound(const std::string& uri) const {
  openni::Array<openni::DeviceInfo> list;
  openni::OpenNI::enumerateDevices(&list);
  if (list.getSize() == 0) {
    return nav::Status::Error("camera_not_found",
                              "camera not found: OpenNI2 sees no device (check the USB cable and "
                              "power, and the udev rules; see hw/README.md)");
  }
  std::string seen;
  bool listed = false;
  for (int i = 0; i < list.getSize(); ++i) {
    seen += (i ? ", " : "") + std::string(list[i].getVendor()) + " " + list[i].getName() + " (" +
            list[i].getUri() + ")";
    listed = listed || uri == list[i].getUri();
  }
  if (!uri.empty() && !listed) {
    return nav::Status::Error("camera_not_found", "camera not found: no device with URI \"" + uri +
                                                      "\"; OpenNI2 sees " + seen);
  }
  return nav::Status::Error("camera_open_failed",
                            "camera found but cannot be opened (" + OniError() +
                                "); OpenNI2 sees " + seen +
                                "; check the udev rules (permissions) and that no other program "
                                "uses it");
}

nav::Result<openni::VideoMode> OpenNiDevice::ChooseDepthMode(const OpenNi2CameraOptions& options) {
  const openni::SensorInfo& info = depth_.getSensorInfo();
  const auto& modes = info.getSupportedVideoModes();
  for (openni::PixelFormat f :
       {openni::PIXEL_FORMAT_DEPTH_1_MM, openni::PIXEL_FORMAT_DEPTH_100_UM}) {
    for (int i = 0; i < modes.getSize(); ++i) {
      const openni::VideoMode& m = modes[i];
      if (m.getPixelFormat() == f && m.getResolutionX() == options.width &&
          m.getResolutionY() == options.height && m.getFps() == options.fps) {
        return m;
      }
    }
  }
  return nav::Status::Error(
      "camera_mode", "the camera has no depth mode " + std::to_string(options.width) + "x" +
                         std::to_string(options.height) + " at " + std::to_string(options.fps) +
                         " fps in 1 mm or 100 um; it offers: " + ModesText(modes) +
                         " (set devices.openni2.width/height/fps)");
}

std::optional<openni::VideoMode> OpenNiDevice::ChooseColorMode(
    const OpenNi2CameraOptions& options) {
  const auto& modes = color_.getSensorInfo().getSupportedVideoModes();
  // Best: the depth's size (no resize); then the depth's aspect, smallest first (least to
  // shrink); then anything in RGB888 at the rate, smallest first.
  std::optional<openni::VideoMode> best;
  int best_rank = 3;
  long long best_pixels = 0;
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (m.getPixelFormat() != openni::PIXEL_FORMAT_RGB888 || m.getFps() != options.fps) continue;
    const int w = m.getResolutionX(), h = m.getResolutionY();
    const long long pixels = static_cast<long long>(w) * h;
    int rank = 2;
    if (w == options.width && h == options.height) {
      rank = 0;
    } else if (static_cast<long long>(w) * options.height ==
               static_cast<long long>(options.width) * h) {
      rank = 1;
    }
    if (rank < best_rank || (rank == best_rank && pixels < best_pixels)) {
      best = m;
      best_rank = rank;
      best_pixels = pixels;
    }
  }
  return best;
}

nav::Result<StreamSetup> OpenNiDevice::Open(const OpenNi2CameraOptions& options) {
  Close();
  if (device_.open(options.uri.empty() ? openni::ANY_DEVICE : options.uri.c_str()) !=
      openni::STATUS_OK) {
    return NotFound(options.uri);
  }
  open_ = true;
  const openni::DeviceInfo& info = device_.getDeviceInfo();
  {
    std::lock_guard<std::mutex> lock(uri_mutex_);
    open_uri_ = info.getUri();
  }
  disconnected_ = false;
  StreamSetup setup;
  setup.uri = info.getUri();
  setup.name = std::string(info.getVendor()) + " " + info.getName();

  if (!device_.hasSensor(openni::SENSOR_DEPTH) ||
      depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    return nav::Status::Error(
        "camera_open_failed",
        "camera " + setup.name + " has no usable depth sensor (" + OniError() + ")");
  }
  auto mode = ChooseDepthMode(options);
  if (!mode.ok()) return mode.status();
  if (depth_.setVideoMode(*mode) != openni::STATUS_OK) {
    return nav::Status::Error("camera_mode", "the camera refused depth mode " + ModeText(*mode) +
                                                 " (" + OniError() + ")");
  }
  setup.width = mode->getResolutionX();
  setup.height = mode->getResolutionY();
  setup.fps = mode->getFps();
  setup.depth_format = FromOni(mode->getPixelFormat());
  frame_period_us_ = 1000000 / std::max(setup.fps, 1);
  // Ask for optical (unmirrored) images; drivers that cannot say so in the frame flag, and the
  // "mirror" option covers drivers that ignore the setting.
  (void)depth_.setMirroringEnabled(false);
  depth_mirrored_ = depth_.getMirroringEnabled();
  FieldOfView fov{depth_.getHorizontalFieldOfView(), depth_.getVerticalFieldOfView()};

  if (options.registration) {
    if (!device_.hasSensor(openni::SENSOR_COLOR)) {
      setup.note = "colour off: the camera has no colour sensor";
    } else if (!device_.isImageRegistrationModeSupported(
                   openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
      setup.note = "colour off: the camera cannot register depth to colour";
    } else if (color_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK) {
      setup.note = "colour off: the colour stream cannot be created (" + OniError() + ")";
    } else if (auto cmode = ChooseColorMode(options); !cmode) {
      setup.note =
          "colour off: no RGB888 colour mode at " + std::to_string(options.fps) +
          " fps (the camera offers: " + ModesText(color_.getSensorInfo().getSupportedVideoModes()) +
          ")";
      color_.destroy();
    } else if (color_.setVideoMode(*cmode) != openni::STATUS_OK ||
               device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) !=
                   openni::STATUS_OK) {
      setup.note = "colour off: registration could not be set up (" + OniError() + ")";
      color_.destroy();
    } else {
      color_on_ = true;
      (void)color_.setMirroringEnabled(false);
      color_mirrored_ = color_.getMirroringEnabled();
      if (device_.setDepthColorSyncEnabled(true) != openni::STATUS_OK) {
        LOG_INFO(kLogModule) << "depth-colour frame sync not supported; pairing by timestamp";
      }
      setup.color = true;
      setup.color_width = cmode->getResolutionX();
      setup.color_height = cmode->getResolutionY();
      // Registered depth is seen from the colour camera, over the part of its image kept.
      const ColorCrop crop =
          RegistrationCrop(setup.color_width, setup.color_height, setup.width, setup.height);
      fov = CroppedFov(
          FieldOfView{color_.getHorizontalFieldOfView(), color_.getVerticalFieldOfView()},
          setup.color_width, setup.color_height, crop);
    }
  }
  setup.fov = fov;
  if (depth_.start() != openni::STATUS_OK) {
    return nav::Status::Error("camera_open_failed",
                              "the depth stream does not start (" + OniError() + ")");
  }
  if (color_on_ && color_.start() != openni::STATUS_OK) {
    setup.note = "colour off: the colour stream does not start (" + OniError() + ")";
    color_.destroy();
    color_on_ = false;
    setup.color = false;
    (void)device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_OFF);
    setup.fov = FieldOfView{depth_.getHorizontalFieldOfView(), depth_.getVerticalFieldOfView()};
  }
  return setup;
}

nav::Result<bool> OpenNiDevice::ReadFrame(nav::Duration timeout,
                                          const std::function<void(const DeviceFrame&)>& sink) {
  if (!open_) return nav::Status::Error("camera_unplugged", "the camera is not open");
  const int timeout_ms =
      static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count());
  openni::VideoStream* streams[] = {&depth_};
  int ready = -1;
  const openni::Status waited =
      openni::OpenNI::waitForAnyStream(streams, 1, &ready, std::max(timeout_ms, 0));
  if (waited == openni::STATUS_TIME_OUT) return false;
  if (waited != openni::STATUS_OK) {
    if (disconnected_) return nav::Status::Error("camera_unplugged", "camera unplugged");
    return nav::Status::Error("camera_stream", "waiting for depth failed: " + OniError());
  }
  openni::VideoFrameRef depth;
  if (depth_.readFrame(&depth) != openni::STATUS_OK || !depth.isValid()) {
    if (disconnected_) return nav::Status::Error("camera_unplugged", "camera unplugged");
    return nav::Status::Error("camera_stream", "reading depth failed: " + OniError());
  }
  DeviceFrame frame;
  frame.depth = View(depth, depth_mirrored_);
  if (color_on_) {
    // Take every colour frame waiting (the newest wins); if none is close to this depth frame
    // yet, wait up to one frame period for its partner (sync sends them close together).
    openni::VideoStream* cs[] = {&color_};
    auto drain = [&](int wait_ms) {
      int r = -1;
      while (openni::OpenNI::waitForAnyStream(cs, 1, &r, wait_ms) == openni::STATUS_OK) {
        openni::VideoFrameRef c;
        if (color_.readFrame(&c) != openni::STATUS_OK || !c.isValid()) break;
        color_frame_ = c;
        wait_ms = 0;
      }
    };
    auto close = [&] {
      if (!color_frame_.isValid()) return false;
      const std::int64_t skew = static_cast<std::int64_t>(color_frame_.getTimestamp()) -
                                static_cast<std::int64_t>(depth.getTimestamp());
      return std::llabs(skew) <= frame_period_us_ / 2;
    };
    drain(0);
    if (!close()) drain(static_cast<int>(frame_period_us_ / 1000) + 1);
    // A depth frame without a close colour frame is still delivered: depth keeps the chair
    // safe, and stale colour must not be presented as registered to it.
    if (close()) frame.color = View(color_frame_, color_mirrored_);
  }
  sink(frame);
  return true;
}

void OpenNiDevice::Close() {
  color_frame_.release();
  if (color_on_) {
    color_.stop();
    color_.destroy();
    color_on_ = false;
  }
  if (depth_.isValid()) {
    depth_.stop();
    depth_.destroy();
  }
  if (open_) {
    device_.close();
    open_ = false;
  }
  std::lock_guard<std::mutex> lock(uri_mutex_);
  open_uri_.clear();
}

}  // namespace

bool OpenNi2Available() { return true; }

nav::Result<std::unique_ptr<DeviceBackend>> MakeOpenNi2Backend() {
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    const std::string why = OniError();
    openni::OpenNI::shutdown();
    return nav::Status::Error(
        "camera_unavailable",
        "OpenNI2 failed to initialise (" + why +
            "); its drivers come with the package libopenni2-0 (/usr/lib/<arch>/OpenNI2/Drivers)");
  }
  const openni::Version v = openni::OpenNI::getVersion();
  LOG_INFO(kLogModule) << "OpenNI " << v.major << "." << v.minor << "." << v.maintenance << "."
                       << v.build << " initialised";
  return std::unique_ptr<DeviceBackend>(new OpenNiDevice());
}

}  // namespace autochair::hw::openni2
