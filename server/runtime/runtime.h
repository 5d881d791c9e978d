#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "nav/core/clock.h"
#include "server/runtime/command.h"
#include "server/runtime/runtime_options.h"
#include "server/runtime/snapshot.h"
#include "server/runtime/stage.h"
#include "server/runtime/state.h"

namespace autochair::server {

// The stack's spine: on each Tick() it applies the queued commands, runs every stage once at
// the clock's time, and publishes an immutable Snapshot. It owns no thread: a runner (real time
// or lockstep) decides when Tick() happens. Post() and snapshot() are safe from any thread;
// everything else belongs to the thread that ticks.
//
// A tick may also publish an early sample: once the stages before the sample point (devices,
// odometry, localization) have run, a snapshot of the state at that moment goes to the sample
// listener, so the pose and status need not wait for perception and navigation. Its navigation
// fields are still the previous tick's (what is in force while this tick plans).
class Runtime {
 public:
  // Called on the tick thread with each tick's early sample and the wall time from the tick's
  // start to the sample, ms. It must return quickly (hand the snapshot to another thread).
  using SampleListener =
      std::function<void(std::shared_ptr<const Snapshot> sample, double sample_ms)>;

  Runtime(RuntimeOptions options, const nav::Clock& clock);
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  void AddStage(std::unique_ptr<Stage> stage);
  // The stages added so far make the early sample: it is taken after they have run, before the
  // ones added later.
  void MarkSamplePoint() { sample_point_ = stages_.size(); }
  // Call before the first tick. Without a listener (lockstep runs) no sample is taken.
  void set_sample_listener(SampleListener listener) { sample_listener_ = std::move(listener); }

  // Queues a command for the next tick. Returns false (and counts a drop) when the queue is
  // full, except for StopCommand, which is always accepted: stopping must never be refused.
  bool Post(Command command);

  void Tick();

  // The snapshot published after the latest tick (a default one before the first tick).
  std::shared_ptr<const Snapshot> snapshot() const;

  const RuntimeOptions& options() const { return options_; }
  nav::Duration period() const { return period_; }
  const RuntimeState& state() const { return state_; }
  // Called by the real-time runner when a tick started late.
  void CountOverrun() { ++loop_.overruns; }

 private:
  void Apply(const Command& command);
  void PublishSample(std::chrono::steady_clock::time_point started);

  RuntimeOptions options_;
  const nav::Clock& clock_;
  nav::Duration period_;
  std::vector<std::unique_ptr<Stage>> stages_;
  std::optional<std::size_t> sample_point_;  // stages that run before the early sample
  SampleListener sample_listener_;
  RuntimeState state_;
  LoopStats loop_;

  mutable std::mutex queue_mutex_;
  std::deque<Command> queue_;
  std::int64_t dropped_commands_ = 0;  // guarded by queue_mutex_

  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace autochair::server
