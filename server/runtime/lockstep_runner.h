#pragma once

#include <functional>

#include "nav/core/clock.h"
#include "server/runtime/runtime.h"

namespace autochair::server {

// Ticks the runtime on a simulated clock as fast as the CPU allows. The clock advances by
// exactly one period per tick, so a run is repeatable bit for bit for a given seed.
class LockstepRunner {
 public:
  LockstepRunner(Runtime& runtime, nav::ManualClock& clock) : runtime_(runtime), clock_(clock) {}

  // Advances the clock one period, then ticks.
  void Step();
  void RunTicks(std::int64_t ticks);
  // Ticks until `duration` of simulated time has passed.
  void RunFor(nav::Duration duration);
  // Ticks until `done(state)` holds after a tick, or `timeout` of simulated time passes.
  // Returns whether `done` held.
  bool RunUntil(const std::function<bool(const RuntimeState&)>& done, nav::Duration timeout);

 private:
  Runtime& runtime_;
  nav::ManualClock& clock_;
};

}  // namespace autochair::server
