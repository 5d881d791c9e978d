#include "tests/hw/openni2/fake_device.h"

#include <chrono>
#include <cmath>
#include <thread>

namespace autochair::hw::openni2::testing {

class FakeDevice final : public DeviceBackend {
 public:
  explicit FakeDevice(FakeCamera& camera) : cam_(camera) {}

  nav::Result<StreamSetup> Open(const OpenNi2CameraOptions& options) override {
    std::lock_guard<std::mutex> lock(cam_.mutex_);
    if (!cam_.plugged_) {
      return nav::Status::Error("camera_not_found", "camera not found: OpenNI2 sees no device");
    }
    if (!cam_.open_error_.ok()) return cam_.open_error_;
    ++cam_.opens_;
    cam_.open_ = true;
    cam_.disconnected_ = false;
    StreamSetup setup = cam_.setup_;
    setup.fps = options.fps;
    return setup;
  }

  nav::Result<bool> ReadFrame(nav::Duration timeout,
                              const std::function<void(const DeviceFrame&)>& sink) override {
    std::optional<RawFrame> frame;
    {
      std::lock_guard<std::mutex> lock(cam_.mutex_);
      if (!cam_.read_error_.ok()) {
        nav::Status s = cam_.read_error_;
        cam_.read_error_ = nav::Status::Ok();
        return s;
      }
      const bool streaming = cam_.open_ && cam_.plugged_ && !cam_.disconnected_;
      if (streaming && !cam_.queue_.empty()) {
        frame = std::move(cam_.queue_.front());
        cam_.queue_.pop_front();
      } else if (streaming && cam_.free_running_) {
        Encoding e;
        e.timestamp_us = cam_.device_us_ += 33'333;
        frame = EncodeAsDevice(RecordedFrame(cam_.next_recorded_++ % RecordedFrameCount()), e);
      }
    }
    const nav::Duration wait =
        frame ? std::chrono::milliseconds(std::min<long>(
                    33, std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()))
              : timeout;
    if (cam_.clock_) {
      cam_.clock_->Advance(wait);
    } else {
      std::this_thread::sleep_for(wait);
    }
    if (!frame) return false;
    sink(frame->View());
    return true;
  }

  bool Disconnected() const override {
    std::lock_guard<std::mutex> lock(cam_.mutex_);
    return cam_.disconnected_;
  }

  void Close() override {
    std::lock_guard<std::mutex> lock(cam_.mutex_);
    if (cam_.open_) ++cam_.closes_;
    cam_.open_ = false;
  }

 private:
  FakeCamera& cam_;
};

void FakeCamera::Plug(bool plugged) {
  std::lock_guard<std::mutex> lock(mutex_);
  plugged_ = plugged;
}

void FakeCamera::FireDisconnect() {
  std::lock_guard<std::mutex> lock(mutex_);
  disconnected_ = true;
}

void FakeCamera::SetOpenError(nav::Status error) {
  std::lock_guard<std::mutex> lock(mutex_);
  open_error_ = std::move(error);
}

void FakeCamera::SetReadError(nav::Status error) {
  std::lock_guard<std::mutex> lock(mutex_);
  read_error_ = std::move(error);
}

void FakeCamera::Queue(RawFrame frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.push_back(std::move(frame));
}

void FakeCamera::SetFreeRunning(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_running_ = on;
}

int FakeCamera::opens() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return opens_;
}

int FakeCamera::closes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closes_;
}

bool FakeCamera::is_open() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return open_;
}

std::unique_ptr<DeviceBackend> FakeCamera::MakeBackend() {
  return std::make_unique<FakeDevice>(*this);
}

StreamSetup FakeCamera::DefaultSetup() {
  StreamSetup s;
  s.uri = "1d27/0601@2/5";
  s.name = "PrimeSense PS1080 (fake)";
  s.width = 640;
  s.height = 480;
  s.fps = 30;
  s.color = true;
  s.color_width = 640;
  s.color_height = 480;
  const nav::CameraIntrinsics k = PrimeSenseIntrinsics();
  s.fov = {2 * std::atan(k.width / 2.0 / k.fx), 2 * std::atan(k.height / 2.0 / k.fy)};
  return s;
}

}  // namespace autochair::hw::openni2::testing
