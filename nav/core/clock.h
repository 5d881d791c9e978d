#pragma once

#include <atomic>

#include "nav/core/time.h"

namespace autochair::nav {

// Where the stack reads the time. The real-time runner uses WallClock; the lockstep runner and
// the simulator share one ManualClock that only moves when told to.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time Now() const = 0;
};

// Monotonic wall time (steady_clock), unaffected by changes of the system date.
class WallClock final : public Clock {
 public:
  Time Now() const override;
};

// Simulated time: starts at `start` and advances only through Advance()/Set().
// Now() may be read from other threads while the owner advances it.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Time start = Time{}) : now_ns_(start.time_since_epoch().count()) {}
  Time Now() const override { return Time(Duration(now_ns_.load(std::memory_order_acquire))); }
  void Advance(Duration d);
  // Moves the clock to `t`; time never goes backwards (debug builds abort if asked to).
  void Set(Time t);

 private:
  std::atomic<std::int64_t> now_ns_;
};

}  // namespace autochair::nav
