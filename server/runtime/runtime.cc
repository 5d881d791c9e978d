#include "server/runtime/runtime.h"

#include "nav/core/log.h"

namespace autochair::server {

Runtime::Runtime(RuntimeOptions options, const nav::Clock& clock)
    : options_(options),
      clock_(clock),
      period_(nav::FromSeconds(1.0 / options.control_hz)),
      snapshot_(std::make_shared<const Snapshot>()) {}

void Runtime::AddStage(std::unique_ptr<Stage> stage) { stages_.push_back(std::move(stage)); }

bool Runtime::Post(Command command) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  const bool is_stop = std::holds_alternative<StopCommand>(command);
  if (!is_stop && queue_.size() >= static_cast<std::size_t>(options_.command_queue_capacity)) {
    ++dropped_commands_;
    return false;
  }
  queue_.push_back(std::move(command));
  return true;
}

void Runtime::Apply(const Command& command) {
  if (const auto* stop = std::get_if<StopCommand>(&command)) {
    if (!state_.estop_latched) {
      LOG_WARNING("runtime") << "e-stop latched by " << stop->source << ": " << stop->reason;
    }
    state_.estop_latched = true;
    state_.estop_reason = stop->reason;
  } else if (const auto* resume = std::get_if<ResumeCommand>(&command)) {
    if (state_.estop_latched) LOG_INFO("runtime") << "e-stop released by " << resume->source;
    state_.estop_latched = false;
    state_.estop_reason.clear();
  } else if (const auto* mode = std::get_if<ModeCommand>(&command)) {
    if (state_.mode != mode->mode) {
      LOG_INFO("runtime") << "mode " << state_.mode << " -> " << mode->mode << " by "
                          << mode->source;
    }
    state_.mode = mode->mode;
  } else if (const auto* pose = std::get_if<InitialPoseCommand>(&command)) {
    state_.initial_pose = nav::MakeStamped(state_.now, pose->map_T_base);
  }
  for (auto& stage : stages_) stage->OnCommand(command, state_);
}

void Runtime::Tick() {
  const auto started = std::chrono::steady_clock::now();

  std::deque<Command> commands;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    commands.swap(queue_);
    loop_.dropped_commands = dropped_commands_;
  }

  state_.now = clock_.Now();
  for (const Command& c : commands) Apply(c);

  TickContext tick;
  tick.now = state_.now;
  tick.period = period_;
  tick.tick = state_.tick;
  tick.map_update = state_.tick % options_.ticks_per_map_update() == 0;
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    if (sample_point_ == i) PublishSample(started);
    stages_[i]->Step(tick, state_);
  }
  if (sample_point_ == stages_.size()) PublishSample(started);
  ++state_.tick;

  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  loop_.last_tick_ms = ms;
  loop_.max_tick_ms = std::max(loop_.max_tick_ms, ms);

  auto snapshot = std::make_shared<const Snapshot>(Snapshot{state_, loop_});
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snapshot_ = std::move(snapshot);
}

void Runtime::PublishSample(std::chrono::steady_clock::time_point started) {
  if (!sample_listener_) return;
  auto sample = std::make_shared<Snapshot>(Snapshot{state_, loop_});
  // Numbered as the tick's end-of-tick snapshot will be, so both carry the same "tick".
  ++sample->state.tick;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  sample_listener_(std::move(sample), ms);
}

std::shared_ptr<const Snapshot> Runtime::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

}  // namespace autochair::server
