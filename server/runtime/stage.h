#pragma once

#include <cstdint>
#include <string_view>

#include "nav/core/time.h"
#include "server/runtime/command.h"
#include "server/runtime/state.h"

namespace autochair::server {

// What a stage learns about the tick it runs in.
struct TickContext {
  nav::Time now{};          // the clock at the start of the tick
  nav::Duration period{};   // nominal control period
  std::int64_t tick = 0;    // index of this tick, from 0
  bool map_update = false;  // true on ticks where the 1 Hz map work runs
};

// One module of the stack as the runtime calls it. A stage adapts a plain nav/ or hw/ class to
// the runtime: it reads its inputs from RuntimeState, calls the module, and writes the outputs
// back. Adding a module means writing one Stage and registering it in the stack builder.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string_view name() const = 0;
  // Applies one queued command (all stages see every command, before the tick's steps).
  virtual void OnCommand(const Command& /*command*/, RuntimeState& /*state*/) {}
  // Runs the stage once; stages run in the order they were added.
  virtual void Step(const TickContext& tick, RuntimeState& state) = 0;
};

}  // namespace autochair::server
