#pragma once

#include <cstdint>
#include <optional>

#include "nav/core/time.h"

namespace autochair::hw::serial {

// Maps the board's millisecond clock onto host time, so encoder counts are stamped when the
// board sampled them rather than when the host happened to read the port (up to a whole tick
// later). The offset host - board is the smallest one seen: the report that waited least in
// buffers. It may creep up slowly, so the estimate follows crystals that drift apart, and it is
// re-estimated at once after a jump larger than any plausible buffering delay.
class BoardClock {
 public:
  // Host time of board instant `board_ms` (extended, never wrapping), given that the report
  // carrying it was read at `received`. Never later than `received`.
  nav::Time ToHost(std::int64_t board_ms, nav::Time received);
  // The board restarted: its clock says nothing about the old offset any more.
  void Reset() { offset_.reset(); }

  // How fast the offset may grow, s per s: 50 ppm crystals drift 0.05 ms/s, so 1 ms/s is ample
  // and still lets the minimum filter hold for seconds.
  static constexpr double kCreepRate = 1e-3;
  // A sample this much above the estimate means the clocks jumped, not a slow read.
  static constexpr nav::Duration kMaxDelay = std::chrono::milliseconds(500);

 private:
  std::optional<nav::Duration> offset_;
  nav::Time last_received_{};
};

}  // namespace autochair::hw::serial
