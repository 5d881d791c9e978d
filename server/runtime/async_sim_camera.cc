#include "server/runtime/async_sim_camera.h"

#include <chrono>
#include <cmath>

#include "server/runtime/thread_priority.h"

namespace autochair::server {

AsyncSimCamera::AsyncSimCamera(hw::sim::Simulator& sim, double camera_hz, std::uint64_t seed,
                               const ThreadPriority& priority)
    : sim_(sim),
      camera_hz_(camera_hz),
      seed_(seed),
      thread_([this, priority] { RenderLoop(priority); }) {}

AsyncSimCamera::~AsyncSimCamera() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::optional<nav::RgbdFrame> AsyncSimCamera::Poll(nav::Time /*now*/) {
  const double t = sim_.elapsed_s();
  // Capture k is due at k / camera_hz (computed from k, so rounding never accumulates); after
  // a late tick the missed captures are skipped, not rendered in a burst.
  if (t + 1e-9 >= static_cast<double>(next_capture_) / camera_hz_) {
    Capture c{sim_.now(), sim_.true_pose(), sim_.PeopleAt(t), next_sequence_++};
    next_capture_ = static_cast<std::int64_t>(std::floor(t * camera_hz_ + 1e-9)) + 1;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) ++dropped_;
      pending_ = std::move(c);
    }
    wake_.notify_one();
  }
  std::optional<nav::RgbdFrame> frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame.swap(ready_);
  }
  if (!frame || !status_.connected) return std::nullopt;
  ++status_.frames;
  return frame;
}

void AsyncSimCamera::SetUnplugged(bool unplugged) {
  status_.connected = !unplugged;
  status_.detail = unplugged ? "unplugged (simulated fault)" : "";
}

void AsyncSimCamera::WaitUntilIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return stop_ || (!pending_ && !rendering_); });
}

std::uint64_t AsyncSimCamera::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

double AsyncSimCamera::last_render_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_render_ms_;
}

void AsyncSimCamera::RenderLoop(ThreadPriority priority) {
  (void)SetThreadPriority(priority);  // refused: render at an ordinary priority
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) break;
    Capture c = std::move(*pending_);
    pending_.reset();
    rendering_ = true;
    lock.unlock();
    const auto started = std::chrono::steady_clock::now();
    hw::sim::SimCameraFrame rendered =
        sim_.camera().Render(c.world_T_base, c.people, c.stamp, seed_, c.sequence);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    lock.lock();
    ready_ = std::move(rendered.frame);  // an older frame not taken yet is dropped
    last_render_ms_ = ms;
    rendering_ = false;
    if (!pending_) idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace autochair::server
