#pragma once

#include <deque>
#include <memory>
#include <mutex>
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
class Runtime {
 public:
  Runtime(RuntimeOptions options, const nav::Clock& clock);
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  void AddStage(std::unique_ptr<Stage> stage);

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

  RuntimeOptions options_;
  const nav::Clock& clock_;
  nav::Duration period_;
  std::vector<std::unique_ptr<Stage>> stages_;
  RuntimeState state_;
  LoopStats loop_;

  mutable std::mutex queue_mutex_;
  std::deque<Command> queue_;
  std::int64_t dropped_commands_ = 0;  // guarded by queue_mutex_

  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Snapshot> snapshot_;
};

}  // namespace autochair::server
