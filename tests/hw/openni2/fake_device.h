#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "hw/openni2/device_backend.h"
#include "nav/core/clock.h"
#include "tests/hw/openni2/device_fixture.h"

namespace autochair::hw::openni2::testing {

// What a test controls of the fake camera; shared with the FakeDevice the link owns, and
// thread-safe (the threaded camera's worker reads it).
class FakeCamera {
 public:
  // With a ManualClock the fake "waits" by advancing it: a ReadFrame without a frame moves
  // the clock by its timeout. Without one (null), ReadFrame sleeps for real, briefly.
  explicit FakeCamera(nav::ManualClock* clock) : clock_(clock) {}

  void Plug(bool plugged);  // an unplugged camera is not found; its stream stops
  void FireDisconnect();    // the driver's "device disconnected" event (stream stops too)
  void SetOpenError(nav::Status error);  // Open fails with it while plugged (ok: opens)
  void SetReadError(nav::Status error);  // the next ReadFrame fails with it
  void Queue(RawFrame frame);            // delivered by a later ReadFrame, in order
  // While streaming and nothing is queued, deliver recorded frames on every read (device time
  // advancing 33 ms per frame).
  void SetFreeRunning(bool on);
  StreamSetup& setup() { return setup_; }

  int opens() const;
  int closes() const;
  bool is_open() const;

  std::unique_ptr<DeviceBackend> MakeBackend();

 private:
  friend class FakeDevice;
  mutable std::mutex mutex_;
  nav::ManualClock* clock_;
  bool plugged_ = true;
  bool disconnected_ = false;
  bool free_running_ = false;
  nav::Status open_error_;
  nav::Status read_error_;
  std::deque<RawFrame> queue_;
  StreamSetup setup_ = DefaultSetup();
  int opens_ = 0;
  int closes_ = 0;
  bool open_ = false;
  std::uint64_t device_us_ = 5'000'000;
  std::size_t next_recorded_ = 0;

  static StreamSetup DefaultSetup();
};

}  // namespace autochair::hw::openni2::testing
