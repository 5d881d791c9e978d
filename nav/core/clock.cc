#include "nav/core/clock.h"

#include <cassert>

namespace autochair::nav {

Time WallClock::Now() const {
  return Time(
      std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now().time_since_epoch()));
}

void ManualClock::Advance(Duration d) {
  assert(d.count() >= 0);
  now_ns_.fetch_add(d.count(), std::memory_order_acq_rel);
}

void ManualClock::Set(Time t) {
  assert(t >= Now());
  now_ns_.store(t.time_since_epoch().count(), std::memory_order_release);
}

}  // namespace autochair::nav
