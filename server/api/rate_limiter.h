#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <unordered_map>

namespace autochair::server::api {

// A token bucket per client key: `burst` requests at once, refilled at `rate_per_s`.
// Thread-safe; idle keys are forgotten so the table stays bounded.
class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  RateLimiter(double rate_per_s, int burst) : rate_(rate_per_s), burst_(burst) {}

  // True when the request may proceed (and takes a token); false: answer 429. On false,
  // *retry_after_s says when a token will be there.
  bool Allow(const std::string& key, Clock::time_point now, double* retry_after_s = nullptr);

 private:
  struct Bucket {
    double tokens = 0;
    Clock::time_point updated;
  };
  double rate_;
  double burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
  Clock::time_point last_sweep_{};
};

}  // namespace autochair::server::api
