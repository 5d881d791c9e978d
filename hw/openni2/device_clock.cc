#include "hw/openni2/device_clock.h"

#include <algorithm>
#include <cstdio>

namespace autochair::hw::openni2 {
namespace {

std::string Seconds(nav::Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", nav::ToSeconds(d));
  return buf;
}

}  // namespace

DeviceClock::Mapping DeviceClock::ToHost(std::uint64_t device_us, nav::Time arrival) {
  const nav::Duration device = std::chrono::microseconds(static_cast<std::int64_t>(device_us));
  const nav::Duration sample = arrival.time_since_epoch() - device;
  Mapping out;
  if (!offset_) {
    offset_ = sample;
  } else if (last_device_us_ && device_us < *last_device_us_) {
    out.resynced = true;
    out.reason =
        "device clock went backwards by " +
        Seconds(std::chrono::microseconds(static_cast<std::int64_t>(*last_device_us_ - device_us)));
    offset_ = sample;
  } else if (sample - *offset_ > kMaxJump) {
    // The device clock advanced far less than ours: it stalled, or the host read late.
    out.resynced = true;
    out.reason = "device clock fell behind by " + Seconds(sample - *offset_);
    offset_ = sample;
  } else if (*offset_ - sample > kMaxJump) {
    out.resynced = true;
    out.reason = "device clock jumped ahead by " + Seconds(*offset_ - sample);
    offset_ = sample;
  } else if (sample < *offset_) {
    offset_ = sample;  // a frame that waited less in buffers: a better estimate
  } else {
    const nav::Duration elapsed = std::max(arrival - last_arrival_, nav::Duration::zero());
    const nav::Duration creep = std::chrono::duration_cast<nav::Duration>(elapsed * kCreepRate);
    offset_ = std::min(sample, *offset_ + creep);
  }
  if (out.resynced) ++resyncs_;
  nav::Time stamp = std::min(nav::Time(device + *offset_), arrival);
  if (last_stamp_ && stamp <= *last_stamp_) stamp = *last_stamp_ + std::chrono::microseconds(1);
  last_stamp_ = stamp;
  last_device_us_ = device_us;
  last_arrival_ = arrival;
  out.stamp = stamp;
  return out;
}

void DeviceClock::Reset() {
  offset_.reset();
  last_device_us_.reset();
  // last_stamp_ is kept: stamps stay increasing across a reopen.
}

}  // namespace autochair::hw::openni2
