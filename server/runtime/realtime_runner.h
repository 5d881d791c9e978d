#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "server/runtime/runtime.h"

namespace autochair::server {

// Ticks the runtime on the wall clock from its own thread, at the runtime's period. A tick that
// overruns its slot is counted, and the schedule restarts from now (no burst of catch-up ticks).
// The runtime must have been built on a WallClock.
class RealtimeRunner {
 public:
  explicit RealtimeRunner(Runtime& runtime) : runtime_(runtime) {}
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
  std::function<void()> after_tick_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_requested_ = false;  // guarded by mutex_
};

}  // namespace autochair::server
