#pragma once

#include <utility>

#include "nav/core/time.h"

namespace autochair::nav {

// A value with the time it describes (the sensor's capture time, not the time it arrived).
// Consumers check Age() against their limit: stale data is a fault, never "nothing there".
template <typename T>
struct Stamped {
  Time stamp{};
  T value{};

  Duration Age(Time now) const { return now - stamp; }
  bool IsOlderThan(Time now, Duration limit) const { return Age(now) > limit; }
};

template <typename T>
Stamped<T> MakeStamped(Time stamp, T value) {
  return Stamped<T>{stamp, std::move(value)};
}

}  // namespace autochair::nav
