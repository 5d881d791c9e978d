#include "hw/openni2/openni2_camera.h"

#include <chrono>

namespace autochair::hw::openni2 {

OpenNi2Camera::OpenNi2Camera(const OpenNi2CameraOptions& options,
                             std::unique_ptr<DeviceBackend> backend, const nav::Clock& clock)
    : link_(options, std::move(backend), clock), link_status_(link_.status()) {
  thread_ = std::thread([this] { Run(); });
}

OpenNi2Camera::~OpenNi2Camera() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::optional<nav::RgbdFrame> OpenNi2Camera::Poll(nav::Time /*now*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!slot_) return std::nullopt;
  std::optional<nav::RgbdFrame> out = std::move(slot_);
  slot_.reset();
  out->sequence = delivered_++;
  return out;
}

CameraStatus OpenNi2Camera::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  CameraStatus s = link_status_;
  s.frames = delivered_;
  return s;
}

void OpenNi2Camera::Run() {
  while (true) {
    link_.Step(kReadWait);  // streaming: waits up to kReadWait for a frame
    std::unique_lock<std::mutex> lock(mutex_);
    if (auto frame = link_.TakeFrame()) slot_ = std::move(frame);  // an untaken one is dropped
    link_status_ = link_.status();
    if (stop_) break;
    if (link_.state() == CameraLink::State::kClosed) {
      // Waiting for the next open attempt: look again every read wait (Step does nothing until
      // the attempt is due), so shutdown stays prompt whatever the link's clock is.
      if (wake_.wait_for(lock, kReadWait, [this] { return stop_; })) break;
    }
  }
  link_.Shutdown();
}

}  // namespace autochair::hw::openni2
