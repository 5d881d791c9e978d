#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "nav/core/rgbd_frame.h"
#include "nav/core/time.h"

namespace autochair::hw {

struct CameraStatus {
  bool connected = false;
  std::uint64_t frames = 0;  // delivered so far
  std::uint64_t errors = 0;  // frames dropped for bad size, decode errors, ...
  std::string detail;        // the newest problem, human-readable
};

// An RGB-D camera: simulated, replayed from a recording, or a real device.
// Calls never block; they come from the tick thread.
class CameraInterface {
 public:
  virtual ~CameraInterface() = default;
  virtual std::string_view name() const = 0;
  // The newest frame captured since the last call (older undelivered ones are dropped), or
  // nullopt when there is none. A consumer that sees no frame for its limit treats the camera
  // as stale: missing data is never "no obstacles".
  virtual std::optional<nav::RgbdFrame> Poll(nav::Time now) = 0;
  virtual CameraStatus status() const = 0;
};

}  // namespace autochair::hw
