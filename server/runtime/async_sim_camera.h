#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "hw/camera_interface.h"
#include "hw/sim/simulator.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server {

// The simulated camera as a real camera driver behaves on the wall clock: a frame is captured
// on the camera's schedule (at the first Poll at or after capture k is due, k / camera_hz after
// the simulation start, with the chair pose and the people of that moment and stamped then),
// rendered on a thread of its own, and handed out by the first Poll after it is done
// (normally the next tick). The tick never waits for a render. A capture that is due while the
// previous one still waits to be rendered replaces it (the camera drops the older frame).
// Only the real-time runner uses it: lockstep runs keep hw::sim::SimCamera, which renders
// inside the tick and is bit-for-bit repeatable. Each frame's bytes are the same function of
// (pose, people, stamp, seed, sequence) as there; only when frames are captured differs.
// While it runs it is the only user of the simulator's DepthCamera. Poll, status and
// SetUnplugged belong to the tick thread; the simulator must outlive this object.
class AsyncSimCamera final : public hw::CameraInterface {
 public:
  // `priority`: the render thread's (real time like the tick, below it, by default).
  AsyncSimCamera(hw::sim::Simulator& sim, double camera_hz, std::uint64_t seed,
                 const ThreadPriority& priority = kCameraPriority);
  // Finishes a render in progress (a few ms) and stops the thread.
  ~AsyncSimCamera() override;
  AsyncSimCamera(const AsyncSimCamera&) = delete;
  AsyncSimCamera& operator=(const AsyncSimCamera&) = delete;

  std::string_view name() const override { return "sim-camera-async"; }
  // Captures when a frame is due (the simulator must have been advanced to `now`), and returns
  // the newest rendered frame not handed out yet.
  std::optional<nav::RgbdFrame> Poll(nav::Time now) override;
  hw::CameraStatus status() const override { return status_; }
  // Fault injection, as SimCamera's: frames still render and are dropped.
  void SetUnplugged(bool unplugged);

  // Blocks until no capture waits and none is rendering (tests; shutdown needs no call).
  void WaitUntilIdle();
  // Captures replaced before they were rendered (the render thread fell a frame behind).
  std::uint64_t dropped() const;
  // Wall time of the newest render, ms (0 before the first).
  double last_render_ms() const;

 private:
  struct Capture {
    nav::Time stamp;
    nav::Pose2 world_T_base;
    std::vector<hw::sim::SolidCylinder> people;
    std::uint64_t sequence = 0;
  };
  void RenderLoop(ThreadPriority priority);

  hw::sim::Simulator& sim_;
  double camera_hz_;
  std::uint64_t seed_;
  // Tick thread only.
  hw::CameraStatus status_{true, 0, 0, ""};
  std::int64_t next_capture_ = 0;  // index of the next capture (0 is at the start)
  std::uint64_t next_sequence_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable wake_;         // a capture is pending, or stop
  std::condition_variable idle_;         // the render thread finished its work
  std::optional<Capture> pending_;       // guarded by mutex_
  std::optional<nav::RgbdFrame> ready_;  // guarded by mutex_
  bool rendering_ = false;               // guarded by mutex_
  bool stop_ = false;                    // guarded by mutex_
  std::uint64_t dropped_ = 0;            // guarded by mutex_
  double last_render_ms_ = 0.0;          // guarded by mutex_
  std::thread thread_;                   // last: starts once everything above is built
};

}  // namespace autochair::server
