#include "nav/executive/navigator.h"

#include "nav/planning/path.h"

#include <limits>
#include <utility>

namespace autochair::nav::executive {
namespace {

// Plan failures that no waiting can fix: the mission fails at once with the planner's code.
bool IsPermanent(const PlanOutcome& outcome) {
  const std::string& code = outcome.status.code();
  if (code == "goal_outside_map" || code == "start_outside_map" || code == "no_map") return true;
  // A goal in a wall of the map (not a person standing on it) never clears.
  return code == "goal_occupied" && !outcome.blocked_by_obstacles;
}

double Seconds(Time from, Time to) { return ToSeconds(to - from); }

constexpr double kProgressM = 0.25;  // the remaining path this much shorter is progress, m
constexpr const char* kYieldingMessage = "Making way for someone walking towards the chair.";

}  // namespace

std::string_view ToString(MissionState state) {
  switch (state) {
    case MissionState::kIdle:
      return "idle";
    case MissionState::kPlanning:
      return "planning";
    case MissionState::kDriving:
      return "driving";
    case MissionState::kWaiting:
      return "waiting";
    case MissionState::kRecovering:
      return "recovering";
    case MissionState::kArrived:
      return "arrived";
    case MissionState::kFailed:
      return "failed";
    case MissionState::kCancelled:
      return "cancelled";
    case MissionState::kStopped:
      return "stopped";
  }
  return "unknown";
}

bool IsActive(MissionState state) {
  return state == MissionState::kPlanning || state == MissionState::kDriving ||
         state == MissionState::kWaiting || state == MissionState::kRecovering;
}

Navigator::Navigator(NavigatorOptions options, PlannerPort& planner, FollowerPort& follower)
    : options_(options), planner_(planner), follower_(follower) {}

Status Navigator::Start(std::vector<NavGoal> waypoints, Time now) {
  if (waypoints.empty()) return Status::Error("invalid_goal", "a mission needs at least one goal");
  goals_.assign(waypoints.begin(), waypoints.end());
  recoveries_ = 0;
  failure_ = Status::Ok();
  path_.clear();
  follower_.Reset();
  lost_since_.reset();
  ResetProgress(now);
  const NavGoal& last = goals_.back();
  Transition(MissionState::kPlanning, now, "goal_accepted",
             last.name.empty() ? "Going to the chosen point" : "Going to " + last.name);
  return Status::Ok();
}

void Navigator::Cancel(Time now, const std::string& why) {
  if (!IsActive(state_)) return;
  goals_.clear();
  path_.clear();
  follower_.Reset();
  Transition(MissionState::kCancelled, now, "cancelled", why);
}

std::optional<NavGoal> Navigator::current_goal() const {
  if (goals_.empty()) return std::nullopt;
  return goals_.front();
}

std::vector<NavigatorEvent> Navigator::TakeEvents() { return std::exchange(events_, {}); }

void Navigator::Transition(MissionState next, Time now, std::string code, std::string message) {
  state_ = next;
  events_.push_back({now, next, std::move(code), std::move(message)});
}

void Navigator::Fail(Time now, const std::string& code, const std::string& message) {
  goals_.clear();
  path_.clear();
  follower_.Reset();
  failure_ = Status::Error(code, message);
  Transition(MissionState::kFailed, now, code, message + " You have control.");
}

bool Navigator::Replan(const Pose2& pose, Time now) {
  last_plan_ = now;
  const PlanOutcome outcome = planner_.Plan(pose, goals_.front().pose);
  last_plan_status_ = outcome.status;
  if (outcome.status.ok()) {
    path_ = outcome.path;
    follower_.SetPath(path_);
    const double remaining = planning::PolylineLength(path_);
    if (remaining < best_remaining_m_ - kProgressM) {
      best_remaining_m_ = remaining;
      progress_time_ = now;
    }
    return true;
  }
  if (IsPermanent(outcome)) {
    Fail(now, outcome.status.code(), outcome.status.message() + ".");
    return false;
  }
  if (state_ != MissionState::kWaiting) {
    StartWaiting(now, "path_blocked",
                 "The way is blocked (" + outcome.status.message() + "), waiting for it to clear.");
  }
  return false;
}

void Navigator::ResetProgress(Time now) {
  best_remaining_m_ = std::numeric_limits<double>::infinity();
  progress_time_ = now;
}

void Navigator::StartWaiting(Time now, const std::string& code, const std::string& message) {
  wait_start_ = now;
  Transition(MissionState::kWaiting, now, code, message);
}

void Navigator::StartRecoveryOrFail(Time now) {
  if (recoveries_ >= options_.max_recoveries) {
    Fail(now, "blocked", "The way stayed blocked.");
    return;
  }
  ++recoveries_;
  follower_.Reset();
  backup_start_ = now;
  backup_from_ = last_pose_.value_or(Pose2());
  Transition(MissionState::kRecovering, now, "backing_up",
             "Still blocked: backing up a little to look for another way.");
}

void Navigator::NextGoal(Time now) {
  const NavGoal reached = goals_.front();
  goals_.pop_front();
  path_.clear();
  follower_.Reset();
  if (goals_.empty()) {
    Transition(MissionState::kArrived, now, "arrived",
               reached.name.empty() ? "Arrived." : "Arrived at " + reached.name + ".");
    return;
  }
  recoveries_ = 0;
  ResetProgress(now);
  Transition(MissionState::kPlanning, now, "waypoint_reached",
             reached.name.empty() ? "Waypoint reached." : "Passed " + reached.name + ".");
}

Twist Navigator::Step(const NavigatorInput& input) {
  if (input.estop_latched) {
    if (IsActive(state_)) {
      goals_.clear();
      path_.clear();
      follower_.Reset();
      Transition(MissionState::kStopped, input.now, "estop", "Stopped. Tap a destination to go.");
    }
    return {};
  }
  if (!IsActive(state_)) return {};
  if (!input.map_T_base) {
    if (!lost_since_) lost_since_ = input.now;
    if (Seconds(*lost_since_, input.now) > options_.localization_timeout_s) {
      Fail(input.now, "localization_lost", "The chair does not know where it is.");
    }
    return {};
  }
  lost_since_.reset();
  const Pose2 pose = *input.map_T_base;
  // A jump in the map pose (a relocalization or a loop closure) or a new map: plan again now.
  // Motion itself moves the pose by at most kFastest m/s between ticks.
  constexpr double kFastest = 2.0;
  bool replan_now = input.map_version != map_version_;
  if (last_pose_ && (last_pose_->translation() - pose.translation()).norm() >
                        options_.replan_jump_m + kFastest * Seconds(last_step_, input.now)) {
    replan_now = true;
  }
  map_version_ = input.map_version;
  last_pose_ = pose;
  last_step_ = input.now;

  // However the time went (waiting, creeping, flapping between blocked and clear), a mission
  // that stops getting closer recovers, and after max_recoveries fails.
  if ((state_ == MissionState::kDriving || state_ == MissionState::kWaiting) &&
      Seconds(progress_time_, input.now) > options_.stall_timeout_s) {
    progress_time_ = input.now;
    StartRecoveryOrFail(input.now);
    return {};
  }
  switch (state_) {
    case MissionState::kPlanning:
      if (!Replan(pose, input.now)) return {};
      Transition(MissionState::kDriving, input.now, "driving", "On the way.");
      return Drive(input, pose);
    case MissionState::kDriving:
      if (replan_now || Seconds(last_plan_, input.now) >= options_.replan_period_s) {
        if (!Replan(pose, input.now)) return {};
      }
      return Drive(input, pose);
    case MissionState::kWaiting:
      return Wait(input, pose);
    case MissionState::kRecovering:
      return Recover(input, pose);
    default:
      return {};
  }
}

Twist Navigator::Drive(const NavigatorInput& input, const Pose2& pose) {
  const FollowOutcome out = follower_.Follow(pose, input.velocity, input.now);
  switch (out.status) {
    case FollowStatus::kArrived:
      NextGoal(input.now);
      return {};
    case FollowStatus::kBlocked:
      StartWaiting(input.now, "path_blocked", "Something is in the way, waiting for it to move.");
      return {};
    case FollowStatus::kYielding:
      StartWaiting(input.now, "yielding", kYieldingMessage);
      return out.cmd;
    case FollowStatus::kFollowing:
      return out.cmd;
  }
  return {};
}

Twist Navigator::Wait(const NavigatorInput& input, const Pose2& pose) {
  if (Seconds(wait_start_, input.now) > options_.wait_for_clear_s) {
    StartRecoveryOrFail(input.now);
    return {};
  }
  // Retry: a fresh plan round the obstacle, or the old path once it clears.
  if (Seconds(last_plan_, input.now) >= options_.retry_period_s) {
    if (!Replan(pose, input.now)) return {};
  } else if (path_.empty() || !last_plan_status_.ok()) {
    return {};
  }
  const FollowOutcome out = follower_.Follow(pose, input.velocity, input.now);
  if (out.status == FollowStatus::kBlocked) return {};
  if (out.status == FollowStatus::kYielding) return out.cmd;
  Transition(MissionState::kDriving, input.now, "path_clear", "The way is clear, going on.");
  if (out.status == FollowStatus::kArrived) {
    NextGoal(input.now);
    return {};
  }
  return out.cmd;
}

Twist Navigator::Recover(const NavigatorInput& input, const Pose2& pose) {
  const double backed = (pose.translation() - backup_from_.translation()).norm();
  if (backed >= options_.backup_distance_m ||
      Seconds(backup_start_, input.now) > options_.backup_timeout_s) {
    Transition(MissionState::kPlanning, input.now, "replanning", "Looking for another way.");
    if (!Replan(pose, input.now)) return {};
    Transition(MissionState::kDriving, input.now, "driving", "On the way.");
    return Drive(input, pose);
  }
  return Twist{-options_.backup_speed, 0.0};
}

}  // namespace autochair::nav::executive
