#include "hw/serial/board_clock.h"

#include <algorithm>

namespace autochair::hw::serial {

nav::Time BoardClock::ToHost(std::int64_t board_ms, nav::Time received) {
  const nav::Duration board = std::chrono::milliseconds(board_ms);
  const nav::Duration sample = received.time_since_epoch() - board;
  if (!offset_ || sample < *offset_ || sample - *offset_ > kMaxDelay) {
    offset_ = sample;
  } else {
    const nav::Duration elapsed = std::max(received - last_received_, nav::Duration::zero());
    const nav::Duration creep = std::chrono::duration_cast<nav::Duration>(elapsed * kCreepRate);
    offset_ = std::min(sample, *offset_ + creep);
  }
  last_received_ = received;
  return std::min(nav::Time(board + *offset_), received);
}

}  // namespace autochair::hw::serial
