#pragma once

#include <chrono>
#include <cstdint>

namespace autochair::nav {

// The stack's clock domain. Time points come from a Clock (wall or simulated), never from
// std::chrono::system_clock directly, so lockstep runs are repeatable.
struct StackClockDomain {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<StackClockDomain>;
  static constexpr bool is_steady = true;
};

using Duration = std::chrono::nanoseconds;
using Time = StackClockDomain::time_point;

constexpr double ToSeconds(Duration d) { return std::chrono::duration<double>(d).count(); }
constexpr double ToSeconds(Time t) { return ToSeconds(t.time_since_epoch()); }
constexpr Duration FromSeconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}
constexpr Time TimeFromSeconds(double s) { return Time(FromSeconds(s)); }

}  // namespace autochair::nav
