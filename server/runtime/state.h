#pragma once

#include <cstdint>
#include <string>

#include "nav/core/time.h"

namespace autochair::server {

// Everything the stack knows, owned by the tick thread. Stages read and write it in order during
// a tick; nothing outside the tick thread touches it (others read Snapshots).
struct RuntimeState {
  std::int64_t tick = 0;  // ticks completed before this one
  nav::Time now{};        // time of the current tick

  bool estop_latched = false;
  std::string estop_reason;
};

}  // namespace autochair::server
