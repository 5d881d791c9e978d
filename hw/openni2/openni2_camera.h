#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "hw/camera_interface.h"
#include "hw/openni2/camera_link.h"
#include "hw/openni2/device_backend.h"
#include "hw/openni2/openni2_options.h"
#include "nav/core/clock.h"

namespace autochair::hw::openni2 {

// An OpenNI2 depth camera (Asus Xtion, PrimeSense, Orbbec Astra, Kinect v1; hw/README.md).
// A worker thread owns the device: it opens it (retrying every reconnect_s while it is
// missing), reads and converts frames into a latest-frame slot, and closes and reopens it when
// it is unplugged or stops sending. Poll only takes the slot, so it never blocks (opening a USB
// camera takes seconds, which the 10 Hz tick cannot wait for); status() says why there are no
// frames ("camera unplugged, retrying every 2 s"), which /readyz shows, while the safety gate
// stops the chair because the newest frame grows old.
class OpenNi2Camera final : public CameraInterface {
 public:
  // Starts the worker at once. `clock` is the stack's (frames are stamped on it); it must
  // outlive the camera.
  OpenNi2Camera(const OpenNi2CameraOptions& options, std::unique_ptr<DeviceBackend> backend,
                const nav::Clock& clock);
  // Stops the worker (after the read in progress, at most kReadWait, or the open in progress,
  // which may take seconds) and closes the device.
  ~OpenNi2Camera() override;
  OpenNi2Camera(const OpenNi2Camera&) = delete;
  OpenNi2Camera& operator=(const OpenNi2Camera&) = delete;

  std::string_view name() const override { return "openni2-camera"; }
  std::optional<nav::RgbdFrame> Poll(nav::Time now) override;
  // connected, frames delivered by Poll, frames rejected, the newest problem.
  CameraStatus status() const override;

  // How long the worker waits for a frame per step: the bound on shutdown time.
  static constexpr nav::Duration kReadWait = std::chrono::milliseconds(50);

 private:
  void Run();

  CameraLink link_;  // worker thread only
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;                   // guarded by mutex_
  std::optional<nav::RgbdFrame> slot_;  // guarded by mutex_
  CameraStatus link_status_;            // guarded by mutex_
  std::uint64_t delivered_ = 0;         // guarded by mutex_
  std::thread thread_;                  // last: starts once everything above is built
};

// Camera "openni2": OpenNI2 initialised, and the camera's worker started, which keeps trying to
// open the device. A missing device is not an error here (the status says so and the chair
// waits for it); a build without OpenNI2 or an OpenNI2 that fails to initialise is. Frames are
// stamped on the wall clock (steady), the real-time runner's.
nav::Result<std::unique_ptr<CameraInterface>> OpenOpenNi2Camera(
    const OpenNi2CameraOptions& options);

// The OpenNI2 device layer (openni2_device.cc), or the error saying the build has none.
nav::Result<std::unique_ptr<DeviceBackend>> MakeOpenNi2Backend();

}  // namespace autochair::hw::openni2
