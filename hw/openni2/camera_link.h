#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hw/camera_interface.h"
#include "hw/openni2/device_backend.h"
#include "hw/openni2/openni2_frames.h"
#include "hw/openni2/openni2_options.h"
#include "nav/core/clock.h"

namespace autochair::hw::openni2 {

// The camera's connection as a state machine over a DeviceBackend, stepped by the camera's
// worker thread (or a test, on a manual clock):
//
//   closed ──open ok──▶ streaming ──unplugged / stream error / no valid frame for
//     ▲  └─open fails: retry after reconnect_s        frame_timeout_s──▶ closed (close,
//     └───────────────────────────────────────────────────────────────── retry after reconnect_s)
//
// While it is closed the status says why, for /readyz: "camera not found ...", "camera
// unplugged, retrying every 2 s", "camera found but cannot be opened: ...". Frames that fail
// the conversion are counted and their reason shown ("wrong frame size 320x240, expected
// 640x480") while the link stays open, until frame_timeout_s without a valid one reopens it.
// Not thread-safe: one thread steps it.
class CameraLink {
 public:
  enum class State { kClosed, kStreaming };

  // `clock` stamps arrivals and schedules retries; it must outlive the link.
  CameraLink(const OpenNi2CameraOptions& options, std::unique_ptr<DeviceBackend> backend,
             const nav::Clock& clock);
  ~CameraLink();
  CameraLink(const CameraLink&) = delete;
  CameraLink& operator=(const CameraLink&) = delete;

  // One step: when closed and a retry is due, opens the device; when streaming, reads at most
  // one frame, waiting at most `max_wait` for it, and checks for unplugs and timeouts.
  void Step(nav::Duration max_wait);
  // Closes the device (shutdown); the link stays closed, with no retry scheduled.
  void Shutdown();

  State state() const { return state_; }
  // When closed: the time of the next open attempt (nullopt after Shutdown).
  std::optional<nav::Time> next_open() const { return next_open_; }
  // The newest valid frame converted since the last call (older ones are dropped).
  std::optional<nav::RgbdFrame> TakeFrame();
  // connected, frames converted, frames rejected, the newest problem.
  const CameraStatus& status() const { return status_; }

  std::uint64_t open_attempts() const { return open_attempts_; }
  std::uint64_t opens() const { return opens_; }
  std::uint64_t losses() const { return losses_; }
  const std::optional<StreamSetup>& setup() const { return setup_; }

 private:
  void TryOpen(nav::Time now);
  void Lose(const std::string& reason);
  std::string RetryText() const;

  OpenNi2CameraOptions options_;
  std::unique_ptr<DeviceBackend> backend_;
  const nav::Clock& clock_;
  State state_ = State::kClosed;
  std::optional<nav::Time> next_open_;  // first attempt at the first Step
  std::optional<StreamSetup> setup_;
  std::optional<FrameConverter> converter_;
  std::optional<nav::RgbdFrame> latest_;
  nav::Time last_valid_{};        // streaming: the newest valid frame, or the open
  std::string last_frame_error_;  // since the newest valid frame
  bool was_streaming_ = false;    // the device streamed before: a missing one was unplugged
  CameraStatus status_{false, 0, 0, "camera not opened yet"};
  std::uint64_t open_attempts_ = 0;
  std::uint64_t opens_ = 0;
  std::uint64_t losses_ = 0;
};

}  // namespace autochair::hw::openni2
