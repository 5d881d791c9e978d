#include "server/api/rate_limiter.h"

#include <algorithm>

namespace autochair::server::api {

bool RateLimiter::Allow(const std::string& key, Clock::time_point now, double* retry_after_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Buckets full again carry no state: drop them now and then (at most once a minute).
  if (now - last_sweep_ > std::chrono::seconds(60)) {
    last_sweep_ = now;
    for (auto it = buckets_.begin(); it != buckets_.end();) {
      const double idle = std::chrono::duration<double>(now - it->second.updated).count();
      it = it->second.tokens + idle * rate_ >= burst_ ? buckets_.erase(it) : std::next(it);
    }
  }
  auto [it, inserted] = buckets_.try_emplace(key, Bucket{burst_, now});
  Bucket& b = it->second;
  if (!inserted) {
    const double dt = std::chrono::duration<double>(now - b.updated).count();
    b.tokens = std::min(burst_, b.tokens + std::max(0.0, dt) * rate_);
    b.updated = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return true;
  }
  if (retry_after_s) *retry_after_s = (1.0 - b.tokens) / rate_;
  return false;
}

}  // namespace autochair::server::api
