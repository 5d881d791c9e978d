#pragma once

#include "nav/core/status.h"

namespace autochair::server {

// How a thread is scheduled. The control tick, the camera driver and the telemetry fan-out run
// real-time (SCHED_FIFO, above every ordinary process), so a busy machine or an HTTP flood
// delays the chair's loop and the rider's telemetry little. Their work per period is bounded
// (the tick sleeps between ticks), and the kernel keeps 5% of each core for ordinary threads.
struct ThreadPriority {
  int realtime = 0;  // SCHED_FIFO priority, 1 (lowest) .. 99; 0: an ordinary thread
  int nice = 0;      // ordinary priority when not real-time or refused, -20 (highest) .. 19
};

// The tick first, then the camera feeding it, then telemetry to clients.
inline constexpr ThreadPriority kTickPriority{20, -10};
inline constexpr ThreadPriority kCameraPriority{10, -10};
inline constexpr ThreadPriority kTelemetryPriority{5, -5};

// Schedules the calling thread (Linux scheduling is per thread). Real time needs
// CAP_SYS_NICE (root, or the systemd unit's AmbientCapabilities=CAP_SYS_NICE) and so may a
// negative nice: when refused, the thread falls back to `nice`, then keeps what it had, and
// the error says so. Never fatal.
nav::Status SetThreadPriority(const ThreadPriority& priority);

}  // namespace autochair::server
