#include "nav/planning/local_controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"
#include "nav/core/twist_motion.h"
#include "nav/planning/line_tracking.h"
#include "nav/planning/velocity_ramp.h"

namespace autochair::nav::planning {
namespace {

// Distance from a disc (centre in the map frame, radius) to a pose's footprint rectangle; 0 or
// less when they overlap.
double DiscGap(const costmap::Footprint& f, const Pose2& pose, const Eigen::Vector2d& centre,
               double radius) {
  const Eigen::Vector2d q = pose.inverse() * centre;
  const double dx = std::max({f.back - q.x(), 0.0, q.x() - f.front});
  const double dy = std::max(std::abs(q.y()) - f.half_width, 0.0);
  return std::hypot(dx, dy) - radius;
}

constexpr double kSharpTurn = 0.6;  // a path turn this sharp (rad within 0.3 m) is a corner
constexpr double kCornerSpeed = 0.2;
// A tracked run: the path turns by less than this within 0.3 m (rad), and the chair is within
// these of its line (further off, the sampler brings it back first).
constexpr double kStraightTurn = 0.03;
constexpr double kRunMaxOffset = 0.15;   // m
constexpr double kRunMaxHeading = 0.35;  // rad  // speed when reaching a corner, m/s
// The way on from a corner is the path's direction this far past it, m.
constexpr double kCornerSpan = 0.35;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPredictionStep = 0.02;  // s
constexpr double kHistory = 1.0;          // commands kept beyond the latency, s
constexpr double kStill = 1e-3;           // m/s or rad/s: below this a rate counts as zero
constexpr double kMoving = 0.02;          // m/s: measured speeds beyond this are driving
// A squeezed step's rollouts may come this much nearer than its start (the clearance estimate
// wobbles by about that as the pose moves between cells), m.
constexpr double kSqueezeSlackM = 0.01;

// The part of [lo, hi] reachable from `value` within one period (accelerating by at most `up`
// away from zero, braking by at most `down`): a single value when they do not meet.
std::pair<double, double> Window(double value, double lo, double hi, double up, double down) {
  const double reach_lo = value - (value > 0 ? down : up);
  const double reach_hi = value + (value < 0 ? down : up);
  if (reach_hi < lo) return {reach_hi, reach_hi};
  if (reach_lo > hi) return {reach_lo, reach_lo};
  return {std::max(reach_lo, lo), std::min(reach_hi, hi)};
}

// Cover of a rectangle by circles along its long axis (see the constructor).
costmap::Footprint Padded(costmap::Footprint f, double padding) {
  f.front += padding;
  f.back -= padding;
  f.half_width += padding;
  return f;
}

double CoverRadius(const costmap::Footprint& f, const std::vector<Eigen::Vector2d>& centres) {
  constexpr double kStep = 0.002;  // m along the outline
  double worst = 0;
  const auto corners = f.Corners();
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d a = corners[e], b = corners[(e + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kStep)));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * i / n;
      double nearest = kInfinity;
      for (const Eigen::Vector2d& c : centres) nearest = std::min(nearest, (p - c).norm());
      worst = std::max(worst, nearest);
    }
  }
  return worst;
}

}  // namespace

Status LocalControllerOptions::Validate() const {
  if (Status s = CheckOptionRanges(*this); !s.ok()) return s;
  if (rotate_done_angle >= rotate_in_place_angle) {
    return Status::Error("invalid_config", "rotate_done_angle must be below rotate_in_place_angle");
  }
  if (rollout_step_s > horizon_s) {
    return Status::Error("invalid_config", "rollout_step_s exceeds horizon_s");
  }
  return Status::Ok();
}

std::string_view ControlStatusCode(ControlStatus status) {
  switch (status) {
    case ControlStatus::kFollowing:
      return "following";
    case ControlStatus::kArrived:
      return "arrived";
    case ControlStatus::kBlocked:
      return "blocked";
    case ControlStatus::kYielding:
      return "yielding";
    case ControlStatus::kNoPath:
      return "no_path";
  }
  return "unknown";
}

LocalController::LocalController(LocalControllerOptions options, costmap::Footprint footprint)
    : options_(options),
      footprint_(footprint),
      padded_footprint_(Padded(footprint, options.footprint_padding)),
      run_footprint_(
          Padded(footprint, std::min(options.run_padding_m, options.footprint_padding))) {
  assert(options_.Validate().ok());
  // Circles of the rectangle's half short side along its long axis, at most a radius apart:
  // distance (from the field) minus radius estimates the clearance, exactly at the sides and
  // the ends' middles; beyond the padded rectangle's cover radius it is certainly free.
  const double length = footprint_.front - footprint_.back;
  const double mid_x = (footprint_.front + footprint_.back) / 2;
  const bool long_in_x = length >= 2 * footprint_.half_width;
  circle_radius_ = long_in_x ? footprint_.half_width : length / 2;
  const double span =
      long_in_x ? length - 2 * circle_radius_ : 2 * (footprint_.half_width - circle_radius_);
  const int n = 1 + static_cast<int>(std::ceil(span / circle_radius_ - 1e-9));
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : -span / 2 + span * i / (n - 1);
    circles_.push_back(long_in_x ? Eigen::Vector2d(mid_x + t, 0) : Eigen::Vector2d(mid_x, t));
  }
  free_distance_ = CoverRadius(padded_footprint_, circles_);
}

void LocalController::SetPath(std::vector<Pose2> path) {
  const bool same_goal =
      !path.empty() && !path_.empty() && IsNear(path.back(), path_.goal(), 0.01, 0.01);
  path_ = LocalPath(std::move(path));
  progress_s_ = 0;
  located_ = false;
  still_steps_ = 0;
  if (!same_goal) {
    mode_ = Mode::kFollow;
    corner_yaw_.reset();
  }
}

void LocalController::Reset() {
  path_ = LocalPath();
  progress_s_ = 0;
  located_ = false;
  still_steps_ = 0;
  mode_ = Mode::kFollow;
  corner_yaw_.reset();
  yield_move_.reset();
  sent_.clear();
}

void LocalController::RecordSent(const Twist& sent) {
  if (!sent_.empty()) sent_.back().twist = sent;
}

Pose2 LocalController::Predict(const ControlInput& in, Twist* velocity) const {
  const Duration latency = FromSeconds(options_.latency_s);
  // The twist in effect at time t: the last command sent at least a latency earlier.
  auto effective = [&](Time t) {
    for (auto it = sent_.rbegin(); it != sent_.rend(); ++it) {
      if (it->time + latency <= t) return it->twist;
    }
    return in.velocity;
  };
  Pose2 pose = in.map_T_base;
  const Time end = in.now + latency;
  Time t = in.pose_stamp.value_or(in.now);
  while (t < end) {
    const Duration step = std::min(FromSeconds(kPredictionStep), end - t);
    pose = pose * IntegrateTwist(effective(t + step / 2), ToSeconds(step));
    t += step;
  }
  *velocity = sent_.empty() ? in.velocity : sent_.back().twist;
  return pose;
}

double LocalController::FootprintGap(const Pose2& pose, const Eigen::Vector2d& centre,
                                     double radius) const {
  return DiscGap(padded_footprint_, pose, centre, radius);
}

double LocalController::FieldAt(const Eigen::Vector2d& p) const {
  // Off the window, read its nearest edge cell: the rollout's end may leave the local map.
  const double r = distance_.resolution();
  const Eigen::Vector2d lo = distance_.origin().array() + 0.5 * r;
  const Eigen::Vector2d hi =
      lo + r * Eigen::Vector2d(distance_.width() - 1, distance_.height() - 1);
  const double d = distance_.DistanceAt(p.cwiseMax(lo).cwiseMin(hi));
  return std::isfinite(d) ? d : 1e9;
}

bool LocalController::PoseClear(const Pose2& pose, double* clearance, bool run) const {
  double nearest = kInfinity;
  for (const Eigen::Vector2d& c : circles_) nearest = std::min(nearest, FieldAt(pose * c));
  *clearance = std::max(0.0, nearest - circle_radius_);
  // The field is between cell centres and FootprintCost counts cells half a cell beyond the
  // outline: 1.5 cells cover both.
  if (nearest > free_distance_ + 1.5 * map_->resolution()) return true;
  const costmap::Cost unknown =
      options_.unknown_is_obstacle ? costmap::kLethalCost : costmap::kFreeCost;
  const costmap::Footprint& footprint = squeeze_ == Squeeze::kBare         ? footprint_
                                        : run || squeeze_ == Squeeze::kRun ? run_footprint_
                                                                           : padded_footprint_;
  if (costmap::FootprintCost(*map_, pose, footprint, unknown) >= costmap::kLethalCost) return false;
  // Squeezed: no nearer to anything than where the step started.
  return squeeze_ == Squeeze::kNone || *clearance >= squeeze_floor_m_;
}

bool LocalController::RolloutClear(const Pose2& start, const Twist& first, bool braking,
                                   double duration, double* clearance, Pose2* end, bool run) const {
  const double dt = options_.rollout_step_s;
  const double decel = options_.max_decel * dt, angular = options_.max_angular_accel * dt;
  Pose2 pose = start;
  Twist twist = first;
  double least = kInfinity;
  double elapsed = 0.0;
  bool still = false;
  while (elapsed < duration - 1e-9 && !still) {
    const double step = std::min(dt, duration - elapsed);
    if (braking && elapsed >= options_.control_period_s - 1e-9) {
      twist = Twist{Ramp(twist.linear, 0.0, 0.0, decel), Ramp(twist.angular, 0.0, 0.0, angular)};
      still = std::abs(twist.linear) < kStill && std::abs(twist.angular) < kStill;
    }
    pose = pose * IntegrateTwist(twist, step);
    elapsed += step;
    double c = 0;
    if (!PoseClear(pose, &c, run)) return false;
    least = std::min(least, c);
    if (moving_) {
      const Time at = rollout_start_ + FromSeconds(elapsed);
      for (const MovingObstacle& m : *moving_) {
        // Already touching at the start: the prediction is wrong there (or it is too late).
        if (FootprintGap(start, m.At(rollout_start_), m.radius) <= 0) continue;
        const double gap = FootprintGap(pose, m.At(at), m.radius);
        if (gap <= 0) return false;
        least = std::min(least, gap);
      }
    }
  }
  // People keep walking after the rollout ends: the chair, standing at its end (it can always
  // stop there), must not be where they will be for a while longer either.
  if (moving_) {
    for (double extra = dt; extra <= options_.people_after_s + 1e-9; extra += dt) {
      const Time at = rollout_start_ + FromSeconds(elapsed + extra);
      for (const MovingObstacle& m : *moving_) {
        if (FootprintGap(start, m.At(rollout_start_), m.radius) <= 0) continue;
        if (FootprintGap(pose, m.At(at), m.radius) <= 0) return false;
      }
    }
  }
  *clearance = least;
  *end = pose;
  return true;
}

std::optional<Twist> LocalController::Sample(const Pose2& start, const Twist& from,
                                             double speed_cap, double s_start, ControlOutput* out,
                                             bool* progressing) const {
  const LocalControllerOptions& o = options_;
  const double dt = o.control_period_s;
  const auto [v_lo, v_hi] = Window(from.linear, 0.0, std::min(speed_cap, o.max_speed),
                                   o.max_accel * dt, o.max_decel * dt);
  const auto [w_lo, w_hi] = Window(from.angular, -o.max_turn_rate, o.max_turn_rate,
                                   o.max_angular_accel * dt, o.max_angular_accel * dt);
  // The carrot comes nearer as the chair slows (near obstacles, into doorways), so a slow chair
  // tracks the path's corners instead of cutting them: about 1.5 s of travel ahead.
  const double lookahead = o.lookahead_m;
  // Never aim past a sharp corner: the chair drives to it and turns there, instead of cutting
  // it (into a door jamb).
  const double corner = path_.NextCorner(s_start, s_start + lookahead, kSharpTurn);
  const Eigen::Vector2d carrot = path_.At(std::min(s_start + lookahead, corner)).point;
  const double s_window = o.horizon_s * o.max_speed + 1.0;
  const int nv = v_hi > v_lo ? o.linear_samples : 1;
  const int nw = w_hi > w_lo ? o.angular_samples : 1;
  double best_cost = kInfinity;
  std::optional<Twist> best;
  bool can_drive = false;  // some constant-speed rollout that moves is admissible
  // Row -1 brakes to a stop after the first period: the way out when every constant-speed
  // rollout would collide within the horizon.
  for (int i = -1; i < nv; ++i) {
    const bool braking = i < 0;
    const double v = braking || nv == 1 ? v_lo : v_lo + (v_hi - v_lo) * i / (nv - 1);
    for (int j = 0; j < nw; ++j) {
      const double w = nw == 1 ? w_lo : w_lo + (w_hi - w_lo) * j / (nw - 1);
      const Twist twist{v, w};
      ++out->rollouts;
      double clearance = 0;
      Pose2 end;
      if (!RolloutClear(start, twist, braking, o.horizon_s, &clearance, &end)) continue;
      ++out->admissible;
      if (!braking && v > kStill) can_drive = true;
      const PathPoint near = path_.Nearest(end.translation(), s_start - 0.5, s_start + s_window);
      const double heading = std::abs(NormalizeAngle(end.yaw() - near.yaw));
      // Distance from the path along the way too, not only at the end: an arc that leaves the
      // path and comes back (cutting a corner into a doorway) is not as good as one that stays.
      double off_path = near.distance;
      if (!braking) {
        for (const double f : {1.0 / 3.0, 2.0 / 3.0}) {
          const Pose2 mid = start * IntegrateTwist(twist, f * o.horizon_s);
          off_path += path_.Nearest(mid.translation(), s_start - 0.5, s_start + s_window).distance;
        }
        off_path /= 3.0;
      }
      const double tight = std::max(0.0, o.comfort_clearance - clearance) / o.comfort_clearance;
      const double cost = o.path_weight * off_path +
                          o.carrot_weight * (end.translation() - carrot).norm() +
                          o.heading_weight * heading + o.obstacle_weight * tight * tight +
                          o.speed_weight * (1.0 - v / o.max_speed) +
                          o.smoothness_weight * std::abs(w - from.angular) /
                              std::max(1e-9, o.max_angular_accel * dt);
      if (cost < best_cost) {
        best_cost = cost;
        best = twist;
      }
    }
  }
  *progressing = can_drive;
  return best;
}

std::optional<Twist> LocalController::TrackRun(const Pose2& start, const Twist& from,
                                               double speed_cap, const PathPoint& near) const {
  const LocalControllerOptions& o = options_;
  const double end = std::min(near.s + o.run_straight_m, path_.length());
  if (end - near.s < 0.2 || path_.NextCorner(near.s, end, kStraightTurn) < end - 1e-6) {
    return std::nullopt;
  }
  const LineError error = ErrorToLine(start, near.point, near.yaw);
  if (std::abs(error.lateral_m) > kRunMaxOffset || std::abs(error.heading) > kRunMaxHeading) {
    return std::nullopt;
  }
  // Narrow: somewhere on the straight ahead (or beside the chair) the way is tight.
  const double room = footprint_.half_width + o.run_room_m;
  bool narrow = false;
  for (double s = near.s - 0.5; s <= end + 1e-9 && !narrow; s += map_->resolution()) {
    narrow = FieldAt(path_.At(s).point) < room;
  }
  if (!narrow) return std::nullopt;
  const double dt = o.control_period_s;
  const double settling = settle_left_m_ > 0 ? o.caster_settle_speed : o.run_speed;
  const double v = Ramp(from.linear, std::min({speed_cap, o.run_speed, settling, o.max_speed}),
                        o.max_accel * dt, o.max_decel * dt);
  const double w_wanted =
      LineTrackingYawRate(error, v, o.run_distance_constant_m, o.run_heading_gain);
  const double w_step = o.max_angular_accel * dt;
  const double w = std::clamp(std::clamp(w_wanted, from.angular - w_step, from.angular + w_step),
                              -o.max_turn_rate, o.max_turn_rate);
  const Twist cmd{v, w};
  // Admissible when the chair can still stop clear after this period.
  double clearance = 0;
  Pose2 rollout_end;
  if (v < kStill || !RolloutClear(start, cmd, /*braking=*/true, o.horizon_s, &clearance,
                                  &rollout_end, /*run=*/true)) {
    return std::nullopt;
  }
  return cmd;
}

std::optional<Twist> LocalController::TurnOnTheSpot(const Pose2& start, const Twist& from,
                                                    double yaw_error) const {
  const LocalControllerOptions& o = options_;
  const double dt = o.control_period_s;
  // Slow enough to stop at the target: w <= sqrt(2 alpha e), with half the limit in reserve.
  const double rate = std::clamp(std::sqrt(o.max_angular_accel * std::abs(yaw_error)),
                                 o.min_turn_rate, o.max_turn_rate);
  const Twist twist{Ramp(from.linear, 0.0, 0.0, o.max_decel * dt),
                    Ramp(from.angular, std::copysign(rate, yaw_error), o.max_angular_accel * dt,
                         o.max_angular_accel * dt)};
  const double duration = std::clamp(
      std::abs(yaw_error) / std::max(std::abs(twist.angular), o.min_turn_rate), dt, o.horizon_s);
  double clearance = 0;
  Pose2 end;
  if (!RolloutClear(start, twist, false, duration, &clearance, &end)) return std::nullopt;
  return twist;
}

Twist LocalController::Brake(const Twist& from) const {
  const double dt = options_.control_period_s;
  return Twist{Ramp(from.linear, 0.0, 0.0, options_.max_decel * dt),
               Ramp(from.angular, 0.0, 0.0, options_.max_angular_accel * dt)};
}

ControlOutput LocalController::Finish(ControlOutput out, const Twist& command, Time now) {
  out.command = command;
  sent_.push_back({now, command});
  const Time oldest = now - FromSeconds(options_.latency_s + kHistory);
  while (!sent_.empty() && sent_.front().time < oldest) sent_.pop_front();
  map_ = nullptr;
  moving_ = nullptr;
  return out;
}

ControlOutput LocalController::Step(const ControlInput& in) {
  const LocalControllerOptions& o = options_;
  ControlOutput out;
  Twist from;
  const Pose2 predicted = Predict(in, &from);
  out.predicted_pose = predicted;
  if (path_.empty()) {
    out.status = ControlStatus::kNoPath;
    return Finish(out, Twist{}, in.now);
  }
  if (in.local_costmap == nullptr) {
    out.status = ControlStatus::kBlocked;
    return Finish(out, Twist{}, in.now);
  }
  map_ = in.local_costmap;
  moving_ = in.moving.empty() ? nullptr : &in.moving;
  // Reversing leaves the casters trailing forwards-facing the wrong way (turning on the spot is
  // counted where the turn is commanded).
  if (in.velocity.linear < -kMoving) {
    settle_left_m_ = o.caster_settle_m;
  } else if (in.velocity.linear > kMoving) {
    settle_left_m_ = std::max(0.0, settle_left_m_ - in.velocity.linear * o.control_period_s);
  }
  rollout_start_ = in.now + FromSeconds(o.latency_s);
  // Clearances matter up to where the footprint is surely free plus the comfort band; the
  // bounded transform is exact that far and several times faster.
  const double reach =
      free_distance_ + circle_radius_ + o.comfort_clearance + 2 * map_->resolution();
  if (o.unknown_is_obstacle) {
    obstacles_ = *map_;
    for (costmap::Cost& c : obstacles_.costs()) {
      if (c == costmap::kNoInformation) c = costmap::kLethalCost;
    }
    costmap::ComputeDistanceField(obstacles_, distance_, reach);
  } else {
    costmap::ComputeDistanceField(*map_, distance_, reach);
  }

  // The chair can end up nearer to something than its margin (a leaf it brushed past, drift in
  // a doorway, an obstacle that appeared): then every rollout starts in collision and it would
  // never move again. This step's margin shrinks to what it has, and no rollout may come nearer.
  squeeze_ = Squeeze::kNone;
  {
    double c = 0;
    for (const Squeeze s : {Squeeze::kNone, Squeeze::kRun, Squeeze::kBare}) {
      squeeze_ = s;
      if (PoseClear(predicted, &c)) break;
      if (s == Squeeze::kBare) squeeze_ = Squeeze::kNone;  // in collision: nothing helps
    }
    squeeze_floor_m_ = c - kSqueezeSlackM;
  }

  const double s_lo = located_ ? progress_s_ - 0.5 : 0.0;
  const double s_hi = located_ ? progress_s_ + 2.0 : path_.length();
  const PathPoint near = path_.Nearest(predicted.translation(), s_lo, s_hi);
  progress_s_ = near.s;
  located_ = true;
  out.cross_track_m = near.distance;
  out.remaining_m = path_.length() - near.s;
  const Pose2& goal = path_.goal();
  const double to_goal = (goal.translation() - predicted.translation()).norm();
  const bool stopped = std::abs(from.linear) <= o.max_decel * o.control_period_s + 1e-9 &&
                       std::abs(from.angular) <= o.max_angular_accel * o.control_period_s + 1e-9;

  if (mode_ == Mode::kArrived) {
    out.status = ControlStatus::kArrived;
    return Finish(out, Twist{}, in.now);
  }
  // Hysteresis: once within the tolerance, only drifting twice as far resumes the approach.
  if (mode_ == Mode::kAlignToGoal && to_goal > 2 * o.xy_goal_tolerance) mode_ = Mode::kFollow;
  if (mode_ != Mode::kAlignToGoal && to_goal <= o.xy_goal_tolerance) mode_ = Mode::kAlignToGoal;

  out.status = ControlStatus::kFollowing;
  if (mode_ == Mode::kAlignToGoal) {
    const double error = NormalizeAngle(goal.yaw() - predicted.yaw());
    if (std::abs(error) <= o.yaw_goal_tolerance) {
      if (stopped) {
        mode_ = Mode::kArrived;
        out.status = ControlStatus::kArrived;
        return Finish(out, Twist{}, in.now);
      }
      return Finish(out, Brake(from), in.now);
    }
    // Aim inside the tolerance so the turn ends within it.
    const double aim = error - std::copysign(o.yaw_goal_tolerance / 2, error);
    if (auto turn = TurnOnTheSpot(predicted, from, aim)) {
      settle_left_m_ = o.caster_settle_m;
      return Finish(out, *turn, in.now);
    }
    out.status = ControlStatus::kBlocked;
    return Finish(out, stopped ? Twist{} : Brake(from), in.now);
  }

  // Heading error to a point a little ahead on the path, but not past a sharp corner (the chair
  // drives to the corner, then turns there).
  const double corner_ahead = path_.NextCorner(near.s, near.s + o.rotate_lookahead_m, kSharpTurn);
  const PathPoint ahead = path_.At(std::min(near.s + o.rotate_lookahead_m, corner_ahead));
  const Eigen::Vector2d to_ahead = ahead.point - predicted.translation();
  const double heading =
      to_ahead.norm() > 0.05 ? std::atan2(to_ahead.y(), to_ahead.x()) : ahead.yaw;
  const double heading_error = NormalizeAngle(heading - predicted.yaw());
  if (mode_ == Mode::kFollow && std::abs(heading_error) > o.rotate_in_place_angle) {
    mode_ = Mode::kTurnToPath;
    turn_done_angle_ = o.rotate_done_angle;
  }
  // At a sharp corner: square up to the way on (the direction just past the corner) before
  // driving it.
  const double corner_at = path_.NextCorner(near.s, near.s + o.corner_reach_m, kSharpTurn);
  if (mode_ == Mode::kFollow && corner_at < near.s + o.corner_reach_m &&
      corner_at < path_.length() - 1e-6) {
    const double way_on = path_.At(corner_at + kCornerSpan).yaw;
    if (std::abs(NormalizeAngle(way_on - predicted.yaw())) > o.corner_align_angle) {
      mode_ = Mode::kTurnToPath;
      turn_done_angle_ = o.corner_align_angle;
      corner_yaw_ = way_on;
    }
  }
  const double turn_error =
      corner_yaw_ ? NormalizeAngle(*corner_yaw_ - predicted.yaw()) : heading_error;
  // Leave the turn once nearly aligned and no longer turning fast, so the sampler starts calm.
  if (mode_ == Mode::kTurnToPath && std::abs(turn_error) < turn_done_angle_ &&
      std::abs(from.angular) <= 2 * o.max_angular_accel * o.control_period_s + 1e-9) {
    mode_ = Mode::kFollow;
    corner_yaw_.reset();
  }
  if (mode_ == Mode::kTurnToPath) {
    if (auto turn = TurnOnTheSpot(predicted, from, turn_error)) {
      settle_left_m_ = o.caster_settle_m;
      return Finish(out, *turn, in.now);
    }
    mode_ = Mode::kFollow;  // no room to turn here: let the sampler find an arc
    corner_yaw_.reset();
  }

  // Approach the goal, and any obstacle on the path, no faster than sqrt(2 a d), with half the
  // braking limit in reserve.
  const double obstacle = ObstacleOnPath(near.s);
  const double to_obstacle = obstacle - o.blocked_margin_m;
  double cap =
      std::max(o.min_approach_speed, std::sqrt(o.max_decel * std::max(0.0, out.remaining_m)));
  if (std::isfinite(obstacle))
    cap = std::min(cap, std::sqrt(o.max_decel * std::max(0.0, to_obstacle)));
  cap = std::min(cap, BlindEdgeCap(near.s));
  // Arrive at a sharp corner slowly enough to turn there.
  const double to_corner =
      path_.NextCorner(near.s, near.s + o.lookahead_m + 1.0, kSharpTurn) - near.s;
  if (to_corner < o.lookahead_m + 1.0 && near.s + to_corner < path_.length() - 1e-6) {
    cap = std::min(cap,
                   std::sqrt(kCornerSpeed * kCornerSpeed + o.max_decel * std::max(0.0, to_corner)));
  }
  // A move making way for someone goes on while it still misses them, whatever the path does.
  if (yield_move_) {
    if (const std::optional<Twist> away = Yield(predicted, from)) {
      still_steps_ = 0;
      out.status = ControlStatus::kYielding;
      return Finish(out, *away, in.now);
    }
  }
  if (const std::optional<Twist> run = TrackRun(predicted, from, cap, near)) {
    still_steps_ = 0;
    ++out.rollouts;
    ++out.admissible;
    return Finish(out, *run, in.now);
  }
  bool progressing = false;
  const std::optional<Twist> best = Sample(predicted, from, cap, near.s, &out, &progressing);
  const bool standing = best && std::abs(best->linear) < kStill && std::abs(best->angular) < kStill;
  still_steps_ = standing && stopped ? still_steps_ + 1 : 0;
  const bool stalled = still_steps_ * o.control_period_s >= o.stall_time_s;
  if (!best || !progressing || stalled || (to_obstacle <= 0.05 && stopped)) {
    // Blocked. Someone walking at the chair will not stop for it: make way if there is room.
    if (const std::optional<Twist> away = Yield(predicted, from)) {
      out.status = ControlStatus::kYielding;
      return Finish(out, *away, in.now);
    }
    out.status = ControlStatus::kBlocked;
    // With no admissible rollout even braking collides: stop as hard as the drive can (the
    // safety gate would too).
    return Finish(out, stopped || !best ? Twist{} : *best, in.now);
  }
  return Finish(out, *best, in.now);
}

double LocalController::BlindEdgeCap(double s) const {
  const LocalControllerOptions& o = options_;
  constexpr double kStep = 0.1;  // m along the path
  const double r = map_->resolution();
  // Whether something lethal lies on the sideways segment from the chair's side out to reach.
  const auto walled = [&](const PathPoint& p, double side) {
    const Eigen::Vector2d normal = side * Eigen::Vector2d(-std::sin(p.yaw), std::cos(p.yaw));
    for (double d = footprint_.half_width; d <= o.blind_reach_m + 1e-9; d += r) {
      const auto cell = map_->WorldToCell(p.point + d * normal);
      if (cell && map_->at(*cell) == costmap::kLethalCost) return true;
    }
    return false;
  };
  // Edges within blind_ahead_m cap the speed at once; further ones (up to the distance it
  // takes to slow down from max_speed) as sqrt(v^2 + a d), with half the braking in reserve.
  const double slow_m =
      (o.max_speed * o.max_speed - o.blind_edge_speed * o.blind_edge_speed) / o.max_decel;
  const double horizon = o.blind_ahead_m + std::max(0.0, slow_m);
  bool before[2] = {false, false};
  for (double ds = 0; ds <= horizon + 1e-9; ds += kStep) {
    const PathPoint p = path_.At(s + ds);
    for (int k = 0; k < 2; ++k) {
      const bool now = walled(p, k == 0 ? 1.0 : -1.0);
      if (ds > 0 && now != before[k]) {
        const double beyond = std::max(0.0, ds - o.blind_ahead_m);
        return std::sqrt(o.blind_edge_speed * o.blind_edge_speed + o.max_decel * beyond);
      }
      before[k] = now;
    }
    if (p.s >= path_.length()) break;
  }
  return kInfinity;
}

double LocalController::ObstacleOnPath(double s) const {
  constexpr double kStep = 0.1;  // m
  // On the path is inside the rectangle: the collision check counts the cells within half a
  // cell of it, which a path the planner checked at other cell centres may graze.
  const costmap::Footprint exact = Padded(footprint_, -0.5 * map_->resolution());
  const auto in_collision = [&](const PathPoint& p) {
    return costmap::FootprintInCollision(*map_, Pose2(p.point.x(), p.point.y(), p.yaw), exact,
                                         options_.unknown_is_obstacle);
  };
  // Set on the path where the chair is, the rectangle may already touch something it brushes
  // past (a leaf, a jamb, within the half cell the check adds): what it is leaving is not in
  // its way, so the check starts where the path first comes clear (within kLeaveM).
  constexpr double kLeaveM = 0.3;
  bool leaving = in_collision(path_.At(s));
  for (double ds = kStep; ds <= options_.path_check_m + 1e-9; ds += kStep) {
    const PathPoint p = path_.At(s + ds);
    const bool hit = in_collision(p);
    leaving = leaving && hit && ds <= kLeaveM + 1e-9;
    if (hit && !leaving) return ds;
    if (p.s >= path_.length()) break;
  }
  return kInfinity;
}

}  // namespace autochair::nav::planning
