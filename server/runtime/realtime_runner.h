#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "server/runtime/runtime.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server {

// Ticks the runtime on the wall clock from its own thread, at the runtime's period. A tick that
// overruns its slot is counted, and the schedule restarts from now (no burst of catch-up ticks).
// The runtime must have been built on a WallClock. The tick thread runs at `priority` (real
// time by default: the control loop goes before HTTP and anything else on the machine; without
// the privilege it falls back and logs why). Ticks that keep overrunning keep one core busy at
// that priority (the kernel still leaves ordinary threads 5% of it). Simulated devices should
// be real-time too (UseAsyncSimCamera).
class RealtimeRunner {
 public:
  explicit RealtimeRunner(Runtime& runtime, ThreadPriority priority = kTickPriority)
      : runtime_(runtime), priority_(priority) {}
  ~RealtimeRunner() { Stop(); }
  RealtimeRunner(const RealtimeRunner&) = delete;
  RealtimeRunner& operator=(const RealtimeRunner&) = delete;

  // Called on the tick thread after every tick (e.g. the systemd watchdog ping).
  void set_after_tick(std::function<void()> f) { after_tick_ = std::move(f); }

  void Start();
  // Returns once the thread has finished its current tick (at most one tick's work).
  void Stop();
  bool running() const { return thread_.joinable(); }

 private:
  void Loop();

  Runtime& runtime_;
  ThreadPriority priority_;
  std::function<void()> after_tick_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_requested_ = false;  // guarded by mutex_
};

}  // namespace autochair::server
