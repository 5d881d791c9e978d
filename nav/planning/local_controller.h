#pragma once

#include <deque>
#include <optional>
#include <string_view>
#include <vector>

#include "nav/core/moving_obstacle.h"
#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/core/time.h"
#include "nav/core/twist.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "nav/planning/local_path.h"

namespace autochair::nav::planning {

// The local controller's settings. Speeds stay under the chair's limits (ChairModel: 1.6 m/s,
// 1.5 rad/s, 0.8 m/s^2); the gentle start (max_accel) keeps the casters from swinging the chair.
struct LocalControllerOptions {
  double max_speed = 1.0;              // cruising speed indoors, m/s
  double max_turn_rate = 1.0;          // rad/s
  double max_accel = 0.5;              // speeding up, m/s^2
  double max_decel = 0.8;              // slowing down, m/s^2
  double max_angular_accel = 1.5;      // rad/s^2, both ways
  double control_period_s = 0.1;       // one Step per period (10 Hz), s
  double latency_s = 0.25;             // from command to wheels: the pose is predicted this far, s
  double xy_goal_tolerance = 0.1;      // arrived within this of the goal position, m
  double yaw_goal_tolerance = 0.15;    // then turned to within this of the goal's yaw, rad
  double horizon_s = 1.7;              // each candidate is rolled out this long, s
  double rollout_step_s = 0.1;         // between the poses checked along a rollout, s
  int linear_samples = 7;              // speeds sampled in the dynamic window
  int angular_samples = 15;            // yaw rates sampled in the dynamic window
  double lookahead_m = 1.5;            // the carrot is this far along the path, m
  double rotate_in_place_angle = 1.0;  // heading error that makes the chair turn on the spot, rad
  double rotate_done_angle = 0.3;      // ...until the error is below this, rad
  double rotate_lookahead_m = 0.6;     // the heading error is measured to this point ahead, m
  // At a sharp corner of the path (the start of a straight run through a doorway) the chair
  // stops and turns on the spot until square to the way on, within corner_align_angle.
  double corner_reach_m = 0.12;      // a corner this close ahead (along the path) is reached, m
  double corner_align_angle = 0.06;  // rad
  double footprint_padding = 0.05;   // margin around the chair for rejecting rollouts, m
  // On a straight stretch of path through a gap with little room each side (a doorway), the
  // chair tracks the line itself instead of the sampler's coarse choice: a few centimetres of
  // drift there touch the frame. Narrow: obstacles nearer the path than the chair's half width
  // plus run_room_m.
  double run_straight_m = 0.8;           // the path must be straight this far ahead, m
  double run_room_m = 0.25;              // m
  double run_speed = 0.4;                // m/s
  double run_distance_constant_m = 0.3;  // line-tracking gain (see LineTrackingYawRate), m
  // The margin for a tracked run's rollouts: it drives slowly along a line held to a centimetre
  // or two, and a 0.9 m door leaves 12 cm each side of a 0.66 m chair (the safety gate keeps
  // its own margin), m.
  double run_padding_m = 0.02;
  double run_heading_gain = 2.0;  // heading feedback on a tracked run that needs no speed, 1/s
  // Casters trailing the wrong way after reversing or turning on the spot swing round over the
  // first few decimetres forward and yaw the chair by several degrees: a tracked run creeps
  // that far so the line tracking can hold the heading.
  double caster_settle_m = 0.3;       // m
  double caster_settle_speed = 0.12;  // m/s
  double comfort_clearance = 0.3;     // closer than this to an obstacle costs, m
  double min_approach_speed = 0.05;   // the goal approach never slows below this, m/s
  double min_turn_rate = 0.1;         // turning on the spot never slows below this, rad/s
  double path_weight = 1.0;           // per m of the rollout's end from the path
  double carrot_weight = 1.0;         // per m of the rollout's end from the carrot
  double heading_weight = 0.4;        // per rad of the end's heading against the path
  double obstacle_weight = 0.6;       // at zero clearance (quadratic up to comfort_clearance)
  double speed_weight = 0.2;          // for standing still instead of driving at max_speed
  double smoothness_weight = 0.01;    // per full window of yaw rate change
  double path_check_m = 3.0;          // the path this far ahead is checked for obstacles on it, m
  double blocked_margin_m = 0.3;      // stop this far (along the path) before an obstacle on it, m
  double stall_time_s = 2.0;          // standing still this long short of the goal is blocked, s
  // Past the end of a wall beside the path (a doorway, a corner, the end of a shelf) someone
  // can step out unseen: the chair passes such an edge slowly enough to stop short of them
  // (0.6 m/s stops within about 0.4 m with 0.25 s latency). An edge is where a sideways look
  // from the path, out to blind_reach_m, goes from meeting an obstacle to meeting none.
  double blind_edge_speed = 0.6;     // m/s
  double blind_ahead_m = 2.5;        // edges this far ahead along the path slow the chair, m
  double blind_reach_m = 1.5;        // how far sideways from the path the look goes, m
  bool unknown_is_obstacle = false;  // unknown cells reject rollouts (off: the camera's blind
                                     // spots behind and beside the chair are unknown)
  // People keep walking after a rollout ends: the chair standing at its end must miss where
  // they will be for this long too (long enough to pull out of a lane and wait), s.
  double people_after_s = 1.5;
  // Making way: people do not avoid the chair. When it cannot go on and someone walking is
  // predicted to come within yield_gap_m of it standing still within yield_horizon_s, it moves
  // (slowly, forwards, sideways in an arc, or back) to where they will pass it.
  double yield_horizon_s = 5.0;  // s
  double yield_gap_m = 0.1;      // m
  double yield_speed = 0.3;      // m/s

  template <class V>
  void VisitFields(V& v) {
    v.Field("max_speed", max_speed, "cruising speed, m/s", Range{0.1, 1.6});
    v.Field("max_turn_rate", max_turn_rate, "yaw rate limit, rad/s", Range{0.1, 1.5});
    v.Field("max_accel", max_accel, "acceleration limit, m/s^2", Range{0.05, 0.8});
    v.Field("max_decel", max_decel, "deceleration limit, m/s^2", Range{0.05, 2.0});
    v.Field("max_angular_accel", max_angular_accel, "yaw acceleration limit, rad/s^2",
            Range{0.1, 5.0});
    v.Field("control_period_s", control_period_s, "control period, s", Range{0.02, 0.5});
    v.Field("latency_s", latency_s, "command latency compensated by prediction, s",
            Range{0.0, 1.0});
    v.Field("xy_goal_tolerance", xy_goal_tolerance, "goal position tolerance, m", Range{0.02, 1.0});
    v.Field("yaw_goal_tolerance", yaw_goal_tolerance, "goal yaw tolerance, rad", Range{0.02, 3.2});
    v.Field("horizon_s", horizon_s, "rollout horizon, s", Range{0.3, 5.0});
    v.Field("rollout_step_s", rollout_step_s, "rollout check step, s", Range{0.02, 0.5});
    v.Field("linear_samples", linear_samples, "speeds sampled", Range{2, 41});
    v.Field("angular_samples", angular_samples, "yaw rates sampled", Range{3, 81});
    v.Field("lookahead_m", lookahead_m, "carrot distance along the path, m", Range{0.2, 5.0});
    v.Field("rotate_in_place_angle", rotate_in_place_angle,
            "heading error that makes the chair turn on the spot, rad", Range{0.2, 3.2});
    v.Field("rotate_done_angle", rotate_done_angle, "heading error that ends turning on the spot",
            Range{0.05, 3.0});
    v.Field("corner_reach_m", corner_reach_m, "a sharp path corner this close is reached, m",
            Range{0.0, 1.0});
    v.Field("corner_align_angle", corner_align_angle,
            "at a corner, turning on the spot ends within this of the way on, rad",
            Range{0.01, 1.0});
    v.Field("rotate_lookahead_m", rotate_lookahead_m, "distance of the heading reference, m",
            Range{0.1, 3.0});
    v.Field("footprint_padding", footprint_padding, "rollout rejection margin, m", Range{0.0, 0.5});
    v.Field("run_straight_m", run_straight_m,
            "straight path ahead that makes a narrow stretch a tracked run, m", Range{0.2, 5.0});
    v.Field("run_room_m", run_room_m,
            "room beside the chair below which a straight stretch is a tracked run, m",
            Range{0.0, 2.0});
    v.Field("run_speed", run_speed, "speed on a tracked run, m/s", Range{0.05, 1.6});
    v.Field("run_distance_constant_m", run_distance_constant_m,
            "distance in which a tracked run corrects an offset, m", Range{0.05, 3.0});
    v.Field("run_padding_m", run_padding_m, "rollout rejection margin on a tracked run, m",
            Range{0.0, 0.5});
    v.Field("run_heading_gain", run_heading_gain, "heading feedback on a tracked run, 1/s",
            Range{0.0, 10.0});
    v.Field("caster_settle_m", caster_settle_m,
            "travel after reversing or turning on the spot done slowly on a tracked run, m",
            Range{0.0, 2.0});
    v.Field("caster_settle_speed", caster_settle_speed,
            "speed on a tracked run while the casters swing round, m/s", Range{0.02, 1.0});
    v.Field("comfort_clearance", comfort_clearance, "clearance below which rollouts cost, m",
            Range{0.01, 2.0});
    v.Field("min_approach_speed", min_approach_speed, "slowest goal approach, m/s",
            Range{0.01, 0.5});
    v.Field("min_turn_rate", min_turn_rate, "slowest turn on the spot, rad/s", Range{0.01, 1.0});
    v.Field("path_weight", path_weight, "cost per m from the path", Range{0, 100});
    v.Field("carrot_weight", carrot_weight, "cost per m from the carrot", Range{0, 100});
    v.Field("heading_weight", heading_weight, "cost per rad of heading error", Range{0, 100});
    v.Field("obstacle_weight", obstacle_weight, "cost at zero clearance", Range{0, 100});
    v.Field("speed_weight", speed_weight, "cost of standing still", Range{0, 100});
    v.Field("smoothness_weight", smoothness_weight, "cost of changing the yaw rate", Range{0, 100});
    v.Field("path_check_m", path_check_m, "path checked ahead for obstacles on it, m",
            Range{0.5, 10.0});
    v.Field("blocked_margin_m", blocked_margin_m, "stop this far before an obstacle on the path, m",
            Range{0.0, 2.0});
    v.Field("stall_time_s", stall_time_s, "standing still this long is blocked, s",
            Range{0.2, 30.0});
    v.Field("blind_edge_speed", blind_edge_speed,
            "speed past the end of a wall beside the path, where someone may step out, m/s",
            Range{0.1, 1.6});
    v.Field("blind_ahead_m", blind_ahead_m, "wall ends this far ahead slow the chair, m",
            Range{0.0, 10.0});
    v.Field("blind_reach_m", blind_reach_m, "sideways reach of the look for wall ends, m",
            Range{0.3, 5.0});
    v.Field("unknown_is_obstacle", unknown_is_obstacle, "unknown cells reject rollouts");
    v.Field("people_after_s", people_after_s,
            "how long the chair standing at a rollout's end must miss people walking, s",
            Range{0.0, 10.0});
    v.Field("yield_horizon_s", yield_horizon_s,
            "a person predicted to reach the standing chair this soon is made way for, s",
            Range{0.5, 10.0});
    v.Field("yield_gap_m", yield_gap_m, "a person coming this close is made way for, m",
            Range{0.0, 1.0});
    v.Field("yield_speed", yield_speed, "top speed while making way, m/s", Range{0.05, 1.0});
  }
  Status Validate() const;
};

enum class ControlStatus {
  kFollowing,  // driving along the path (or turning towards it, or slowing for an obstacle)
  kArrived,    // within both goal tolerances and stopped; stays so until a new goal
  kBlocked,    // no admissible rollout makes progress: braking or stopped
  kYielding,   // blocked, and moving out of the way of someone walking towards the chair
  kNoPath,     // no path set
};
// "following", "arrived", "blocked", "yielding", "no_path".
std::string_view ControlStatusCode(ControlStatus status);

struct ControlInput {
  Time now{};
  Pose2 map_T_base;                // pose estimate in the costmap's frame
  std::optional<Time> pose_stamp;  // when map_T_base was true; nullopt: at `now`
  Twist velocity;                  // measured (odometry); used until commands have been sent
  const costmap::Costmap* local_costmap = nullptr;  // not owned; null: blocked
  // People and other moving things, predicted along each rollout (the chair keeps out of where
  // they will be when it gets there).
  std::vector<MovingObstacle> moving;
};

struct ControlOutput {
  Twist command;
  ControlStatus status = ControlStatus::kNoPath;
  Pose2 predicted_pose;      // where the command will take effect (now + latency)
  double cross_track_m = 0;  // predicted pose from the path, m
  double remaining_m = 0;    // along the path to the goal, m
  int rollouts = 0;          // candidates evaluated
  int admissible = 0;        // of which collision-free
};

// A sampled (DWA-style) local controller for a differential drive, one Step per control period.
//
// Each step predicts the pose at now + latency from the pose estimate and the commands already
// sent but not yet effective, samples (v, w) in the window reachable from the last command
// within one period, rolls each out for the horizon, rejects those whose padded footprint
// touches a lethal cell, and picks the cheapest by distance from the path, distance from a
// carrot ahead on the path, heading against the path, clearance, speed and smoothness. It does
// not detour round an obstacle on the path (the 1 Hz global replan does): it stops
// blocked_margin_m before it and reports blocked, as it does when it stands still too long. A large
// heading error is first turned away on the spot; the goal is approached no faster than
// sqrt(2 a d); within the xy tolerance the chair stops, turns to the goal's yaw and then stays
// arrived (no re-approach, no oscillation) until a path to another goal is set.
class LocalController {
 public:
  // Debug builds abort on options that fail Validate().
  LocalController(LocalControllerOptions options, costmap::Footprint footprint);

  // A new path (map frame, start to goal). A path to the same goal as the current one (a 1 Hz
  // replan) keeps the arrival state and the command history; an empty path clears it.
  void SetPath(std::vector<Pose2> path);
  // Forgets the path, the arrival state and the command history (after a stop or a recovery).
  void Reset();
  // The command actually sent for the last Step, when the safety gate limited or zeroed it: the
  // prediction and the acceleration window then start from what the chair was really told.
  void RecordSent(const Twist& sent);

  ControlOutput Step(const ControlInput& input);

  const LocalControllerOptions& options() const { return options_; }
  const LocalPath& path() const { return path_; }

 private:
  enum class Mode { kFollow, kTurnToPath, kAlignToGoal, kArrived };
  struct Sent {
    Time time;
    Twist twist;
  };

  // The pose at now + latency, and the velocity then (the last command sent, or the measured
  // velocity before any).
  Pose2 Predict(const ControlInput& in, Twist* velocity) const;
  // The best admissible sample in the dynamic window around `from`; nullopt when none is.
  // `progressing` is false when no admissible rollout drives on (only braking ones are left).
  std::optional<Twist> Sample(const Pose2& start, const Twist& from, double speed_cap,
                              double s_start, ControlOutput* out, bool* progressing) const;
  // Rolls `first` out for `duration` s from `start` (with `braking`, slowing down at the
  // limits after the first period); true when the padded footprint stays clear. Returns the
  // smallest clearance estimate (m) and the last pose.
  // From a moving obstacle's disc to the padded footprint at `pose`, m (≤ 0: touching).
  double FootprintGap(const Pose2& pose, const Eigen::Vector2d& centre, double radius) const;
  // `run`: with the tracked run's margin instead of footprint_padding.
  bool RolloutClear(const Pose2& start, const Twist& first, bool braking, double duration,
                    double* clearance, Pose2* end, bool run = false) const;
  bool PoseClear(const Pose2& pose, double* clearance, bool run = false) const;
  // The distance field at p, m, clamped onto the window; large beyond its bound.
  double FieldAt(const Eigen::Vector2d& p) const;
  // Turns on the spot through `yaw_error` (rad, the sign says which way) while braking v;
  // nullopt if that would collide.
  std::optional<Twist> TurnOnTheSpot(const Pose2& start, const Twist& from, double yaw_error) const;
  // Arc length ahead of s (m) where the chair's rectangle, set on the path facing along it, first
  // touches a lethal cell; infinity when clear for path_check_m.
  double ObstacleOnPath(double s) const;
  // The speed cap for the nearest wall end beside the path ahead of s (see blind_edge_speed);
  // infinity when there is none within reach.
  double BlindEdgeCap(double s) const;
  // On a narrow straight run (see LocalControllerOptions::run_straight_m): the line-tracking
  // command within the dynamic window, when it is admissible; nullopt otherwise.
  std::optional<Twist> TrackRun(const Pose2& start, const Twist& from, double speed_cap,
                                const PathPoint& near) const;
  // When someone walking will come within yield_gap_m of the chair standing at `start` within
  // yield_horizon_s: the admissible move that keeps furthest from everything over that time
  // (people, then obstacles), if it gains on standing still; nullopt otherwise.
  // A chosen move is kept while it still misses everyone: chosen afresh each period, the
  // choice wavers as the person nears, and the chair ends up standing half out of their way.
  std::optional<Twist> Yield(const Pose2& start, const Twist& from);
  // The smallest gap between the chair standing at `pose` and the moving obstacles over
  // [rollout start + from_s, + to_s] (m; those already touching at `start` are skipped), and
  // the time of the first contact (s after the rollout start; infinity: none).
  struct PeopleGap {
    double gap;
    double contact_s;
  };
  PeopleGap MovingGap(const Pose2& pose, const Pose2& start, double from_s, double to_s) const;
  double YieldScore(const PeopleGap& gap) const;
  // A way of making way: `first` for switch_s, then `then` until move_s, then standing.
  struct YieldMove {
    Twist first, then;
    double switch_s = 0;
    double move_s = 0;
    Time started{};  // when its first pose was reached (a rollout start)
  };
  // The move's part from move time `from_s` on, from `start`, then standing until horizon_s:
  // the gap to the people and (in *clearance) to obstacles; false when it meets an obstacle.
  bool RollYieldMove(const Pose2& start, const YieldMove& move, double from_s, double horizon_s,
                     PeopleGap* gap, double* clearance) const;
  // One period of braking from `from` at the limits.
  Twist Brake(const Twist& from) const;
  ControlOutput Finish(ControlOutput out, const Twist& command, Time now);

  LocalControllerOptions options_;
  costmap::Footprint footprint_;          // unpadded
  costmap::Footprint padded_footprint_;   // for rejecting rollouts
  costmap::Footprint run_footprint_;      // the same on a tracked run
  std::vector<Eigen::Vector2d> circles_;  // base-frame centres of circles covering the footprint
  double circle_radius_ = 0;              // their radius: clearance = distance - radius
  double free_distance_ = 0;  // distance at every centre beyond which the padded footprint is free

  LocalPath path_;
  double progress_s_ = 0;  // arc length reached, m
  bool located_ = false;   // progress_s_ is known (false: search the whole path)
  int still_steps_ = 0;    // consecutive steps commanding zero while following
  Mode mode_ = Mode::kFollow;
  double turn_done_angle_ = 0.0;  // the heading error that ends the current turn on the spot, rad
  double settle_left_m_ = 0.0;    // forward travel before the casters trail again, m
  std::optional<double> corner_yaw_;       // the heading a turn at a path corner ends at, rad
  std::optional<YieldMove> yield_move_;    // the move making way, while it lasts
  std::deque<Sent> sent_;                  // recent commands, oldest first
  const costmap::Costmap* map_ = nullptr;  // during Step only
  // This step's margin, when the chair starts it nearer to an obstacle than footprint_padding
  // (kRun: run_padding_m; kBare: none), and the clearance rollouts must keep then, m.
  enum class Squeeze { kNone, kRun, kBare };
  Squeeze squeeze_ = Squeeze::kNone;
  double squeeze_floor_m_ = 0.0;
  const std::vector<MovingObstacle>* moving_ = nullptr;  // during Step only
  Time rollout_start_{};             // when a rollout's first pose is reached (now + latency)
  costmap::DistanceField distance_;  // of the current Step's costmap (bounded)
  costmap::Costmap obstacles_;       // scratch: unknown as lethal, when asked
};

}  // namespace autochair::nav::planning
