#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "nav/core/time.h"

namespace autochair::hw::openni2 {

// Maps a camera's microsecond frame timestamps (its own clock, started at power-up) onto the
// stack's clock, so a frame is stamped when it was captured rather than when the worker read
// it. The offset host - device is estimated from the first frame and then kept at the
// smallest one seen (the frame that waited least in USB and driver buffers), creeping up
// slowly to follow crystals that drift apart. It is re-estimated at once when the device clock
// goes backwards (the camera restarted) or jumps by more than any plausible buffering delay.
// Stamps never exceed the arrival time and strictly increase.
class DeviceClock {
 public:
  struct Mapping {
    nav::Time stamp{};      // capture time on the stack's clock
    bool resynced = false;  // the offset was re-estimated (not on the first frame)
    std::string reason;     // why, when resynced: "device clock went backwards by 2.000 s"
  };

  // `device_us`: the frame's device timestamp; `arrival`: when the host read it.
  Mapping ToHost(std::uint64_t device_us, nav::Time arrival);
  // Forget the offset (the device was reopened: its clock restarted).
  void Reset();

  std::optional<std::uint64_t> last_device_us() const { return last_device_us_; }
  std::uint64_t resyncs() const { return resyncs_; }

  // How fast the offset may grow, s per s: 50 ppm crystals drift 0.05 ms/s, so 1 ms/s is ample
  // and still lets the minimum filter hold for seconds.
  static constexpr double kCreepRate = 1e-3;
  // A frame this much later than the estimate, or a device clock this much ahead of it, means
  // the clocks jumped: far more than a few frames of buffering at 30 Hz.
  static constexpr nav::Duration kMaxJump = std::chrono::milliseconds(500);

 private:
  std::optional<nav::Duration> offset_;  // host - device
  std::optional<std::uint64_t> last_device_us_;
  nav::Time last_arrival_{};
  std::optional<nav::Time> last_stamp_;
  std::uint64_t resyncs_ = 0;
};

}  // namespace autochair::hw::openni2
