#include "server/runtime/lockstep_runner.h"

namespace autochair::server {

void LockstepRunner::Step() {
  clock_.Advance(runtime_.period());
  runtime_.Tick();
}

void LockstepRunner::RunTicks(std::int64_t ticks) {
  for (std::int64_t i = 0; i < ticks; ++i) Step();
}

void LockstepRunner::RunFor(nav::Duration duration) {
  const nav::Time end = clock_.Now() + duration;
  while (clock_.Now() + runtime_.period() <= end) Step();
}

bool LockstepRunner::RunUntil(const std::function<bool(const RuntimeState&)>& done,
                              nav::Duration timeout) {
  const nav::Time end = clock_.Now() + timeout;
  while (clock_.Now() < end) {
    Step();
    if (done(runtime_.state())) return true;
  }
  return false;
}

}  // namespace autochair::server
