#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/core/time.h"
#include "nav/core/twist.h"

namespace autochair::nav::executive {

// The mission's state, as the rider's tablet shows it.
enum class MissionState {
  kIdle,        // no goal
  kPlanning,    // looking for a path
  kDriving,     // following the path
  kWaiting,     // the way is blocked (a person, a trolley): stopped, waiting for it to clear
  kRecovering,  // backing up a little before planning again
  kArrived,     // at the last waypoint
  kFailed,      // gave up: control is back with the rider, with a reason
  kCancelled,   // the rider or caregiver cancelled
  kStopped,     // the e-stop ended the mission
};
std::string_view ToString(MissionState state);
// True while the navigator is trying to reach a goal (planning, driving, waiting, recovering).
bool IsActive(MissionState state);

// A place to go: a map pose, and the destination's name when it has one ("kitchen").
struct NavGoal {
  Pose2 pose;
  std::string name;
};

// What the navigator asks of a global planner. `blocked_by_obstacles` says a failed plan would
// succeed on the map without the live obstacles (someone is in the way, wait) rather than
// never (the goal is walled off, give up).
struct PlanOutcome {
  Status status;
  std::vector<Pose2> path;  // map frame, start to goal
  bool blocked_by_obstacles = false;
};
class PlannerPort {
 public:
  virtual ~PlannerPort() = default;
  virtual PlanOutcome Plan(const Pose2& start, const Pose2& goal) = 0;
};

// What the navigator asks of the local controller.
// kYielding: blocked, but moving out of someone's way (the command says how); the mission waits.
enum class FollowStatus { kFollowing, kArrived, kBlocked, kYielding };
struct FollowOutcome {
  Twist cmd;
  FollowStatus status = FollowStatus::kFollowing;
};
class FollowerPort {
 public:
  virtual ~FollowerPort() = default;
  virtual void SetPath(const std::vector<Pose2>& path) = 0;
  virtual FollowOutcome Follow(const Pose2& map_T_base, const Twist& velocity, Time now) = 0;
  // Forgets the path and any command history (after a stop or a recovery).
  virtual void Reset() = 0;
};

struct NavigatorOptions {
  double replan_period_s = 1.0;         // replans this often while driving, s (the paper's 1 Hz)
  double wait_for_clear_s = 6.0;        // how long a blocked way may take to clear, s
  double retry_period_s = 0.5;          // replans this often while waiting, s
  int max_recoveries = 2;               // back-ups per goal before giving up
  double backup_distance_m = 0.3;       // how far a recovery backs up, m
  double backup_speed = 0.15;           // m/s
  double backup_timeout_s = 4.0;        // a back-up that makes no progress ends after this, s
  double localization_timeout_s = 2.0;  // lost this long: the mission fails, s
  double replan_jump_m = 0.25;          // a localization correction this large replans at once, m
  // No progress for this long (the remaining path never 0.25 m shorter), however the time
  // was spent (waiting, creeping, flapping between blocked and clear): recover or give up, s.
  double stall_timeout_s = 20.0;

  template <class V>
  void VisitFields(V& v) {
    v.Field("replan_period_s", replan_period_s, "replanning period while driving, s",
            Range{0.1, 10});
    v.Field("wait_for_clear_s", wait_for_clear_s,
            "how long to wait for a blocked way to clear before recovering, s", Range{0, 60});
    v.Field("retry_period_s", retry_period_s, "replanning period while waiting, s", Range{0.1, 10});
    v.Field("max_recoveries", max_recoveries, "back-ups per goal before giving up", Range{0, 10});
    v.Field("backup_distance_m", backup_distance_m, "back-up distance of a recovery, m",
            Range{0, 1});
    v.Field("backup_speed", backup_speed, "back-up speed, m/s", Range{0.05, 0.5});
    v.Field("backup_timeout_s", backup_timeout_s, "longest back-up, s", Range{0.5, 20});
    v.Field("localization_timeout_s", localization_timeout_s,
            "time without localization before the mission fails, s", Range{0.1, 30});
    v.Field("replan_jump_m", replan_jump_m,
            "localization correction that triggers an immediate replan, m", Range{0.01, 10});
    v.Field("stall_timeout_s", stall_timeout_s,
            "time without progress before recovering or giving up, s", Range{1, 600});
  }
};

// A state change or notice for the UI: `code` is stable snake_case ("goal_occupied",
// "blocked", "arrived"), `message` is for the rider.
struct NavigatorEvent {
  Time stamp{};
  MissionState state = MissionState::kIdle;
  std::string code;
  std::string message;
};

struct NavigatorInput {
  Time now{};
  std::optional<Pose2> map_T_base;  // nullopt: not localized (or stale)
  Twist velocity;                   // measured, base frame
  bool estop_latched = false;
  std::uint64_t map_version = 0;  // changes when the map or the zones change: replan
};

// The mission state machine: goals in, a velocity request out (the safety gate comes after).
// Bounded: a blocked way is waited for, then backed away from at most max_recoveries times,
// then the mission fails with `blocked` and the rider has control again. Never spins forever.
class Navigator {
 public:
  Navigator(NavigatorOptions options, PlannerPort& planner, FollowerPort& follower);

  // Starts a mission through the waypoints (the last is the destination). An empty list is
  // refused. Replaces any running mission.
  Status Start(std::vector<NavGoal> waypoints, Time now);
  // Ends a running mission as cancelled (no effect when none runs).
  void Cancel(Time now, const std::string& why);

  // One control tick: returns the velocity to request (zero unless driving or recovering).
  Twist Step(const NavigatorInput& input);

  MissionState state() const { return state_; }
  const std::vector<Pose2>& path() const { return path_; }
  std::optional<NavGoal> current_goal() const;
  std::size_t waypoints_left() const { return goals_.size(); }
  int recoveries_used() const { return recoveries_; }
  // The reason of the last failure (ok when the last mission did not fail).
  const Status& failure() const { return failure_; }
  // Events since the last call, oldest first.
  std::vector<NavigatorEvent> TakeEvents();

 private:
  void Transition(MissionState next, Time now, std::string code, std::string message);
  void Fail(Time now, const std::string& code, const std::string& message);
  // Plans from pose to the current goal; true when a path was set.
  bool Replan(const Pose2& pose, Time now);
  Twist Drive(const NavigatorInput& input, const Pose2& pose);
  Twist Wait(const NavigatorInput& input, const Pose2& pose);
  Twist Recover(const NavigatorInput& input, const Pose2& pose);
  void StartWaiting(Time now, const std::string& code, const std::string& message);
  void StartRecoveryOrFail(Time now);
  void NextGoal(Time now);
  void ResetProgress(Time now);

  NavigatorOptions options_;
  PlannerPort& planner_;
  FollowerPort& follower_;

  MissionState state_ = MissionState::kIdle;
  std::deque<NavGoal> goals_;
  std::vector<Pose2> path_;
  Status failure_;
  std::vector<NavigatorEvent> events_;
  int recoveries_ = 0;
  Time last_plan_{};
  Time wait_start_{};
  Time backup_start_{};
  Pose2 backup_from_;
  std::optional<Time> lost_since_;
  std::optional<Pose2> last_pose_;
  Time last_step_{};
  std::uint64_t map_version_ = 0;
  Status last_plan_status_;
  // Progress: the shortest remaining path length seen for this goal, and when it was seen.
  double best_remaining_m_ = 0.0;
  Time progress_time_{};
};

}  // namespace autochair::nav::executive
