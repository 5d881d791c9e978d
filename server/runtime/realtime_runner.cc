#include "server/runtime/realtime_runner.h"

#include <chrono>

#include "nav/core/log.h"

namespace autochair::server {

void RealtimeRunner::Start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = false;
  }
  thread_ = std::thread([this] { Loop(); });
}

void RealtimeRunner::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RealtimeRunner::Loop() {
  if (nav::Status s = SetThreadPriority(priority_); !s.ok()) {
    LOG_WARNING("runtime") << "tick thread: " << s.message();
  }
  using SteadyClock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(runtime_.period());
  auto deadline = SteadyClock::now();
  while (true) {
    runtime_.Tick();
    if (after_tick_) after_tick_();
    deadline += period;
    const auto now = SteadyClock::now();
    if (now > deadline) {
      runtime_.CountOverrun();
      deadline = now;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (wake_.wait_until(lock, deadline, [this] { return stop_requested_; })) return;
  }
}

}  // namespace autochair::server
