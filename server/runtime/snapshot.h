#pragma once

#include <cstdint>
#include <string>

#include "nav/core/time.h"
#include "server/runtime/state.h"

namespace autochair::server {

// Loop health, measured by the runtime and its runner.
struct LoopStats {
  double last_tick_ms = 0.0;          // wall time the last tick took
  double max_tick_ms = 0.0;           // worst tick so far
  std::int64_t overruns = 0;          // ticks that started late because the previous one overran
  std::int64_t dropped_commands = 0;  // commands refused because the queue was full
};

// An immutable copy of what the server may show, published after every tick.
struct Snapshot {
  RuntimeState state;
  LoopStats loop;
};

}  // namespace autochair::server
