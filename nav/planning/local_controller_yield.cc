// The local controller's way out of a person's path: people walking do not avoid the chair, so
// a chair that waits where someone will walk gets walked into.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "nav/core/twist_motion.h"
#include "nav/planning/local_controller.h"
#include "nav/planning/velocity_ramp.h"

namespace autochair::nav::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The move is held for one of these shares of the horizon, then the chair stands there: short
// moves step aside, long ones back far enough out of a lane the chair had begun to cross.
constexpr std::array<double, 2> kMoveShares = {0.5, 1.0};
// After the move the chair must stand clear for at least this long too: a move that only keeps
// ahead of someone until the horizon ends is a chase, s.
constexpr double kStandAfterS = 3.0;
// Gaps beyond this count the same: further off than this the person surely passes, m.
constexpr double kEnoughGapM = 0.4;
// A move must gain this much score over standing still (see YieldScore), m of gap.
constexpr double kMinGain = 0.05;
// Reversing is blind (the camera looks forwards): it must gain this much more.
constexpr double kReversePenalty = 0.1;
// Among moves that gain as much, the one further from obstacles (per m of clearance).
constexpr double kClearanceWeight = 0.1;
// Sampled speeds (share of yield_speed) and yaw rates (share of max_turn_rate).
constexpr std::array<double, 5> kSpeeds = {-1.0, -0.5, 0.0, 0.5, 1.0};
constexpr std::array<double, 7> kTurns = {-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6};
// How long a two-part move turns on the spot before it drives straight, s.
constexpr std::array<double, 2> kTurnFirstS = {0.5, 1.0};

}  // namespace

LocalController::PeopleGap LocalController::MovingGap(const Pose2& pose, const Pose2& start,
                                                      double from_s, double to_s) const {
  PeopleGap out{kInfinity, kInfinity};
  if (!moving_) return out;
  const double dt = options_.rollout_step_s;
  for (const MovingObstacle& m : *moving_) {
    if (FootprintGap(start, m.At(rollout_start_), m.radius) <= 0) continue;
    for (double t = from_s; t <= to_s + 1e-9; t += dt) {
      const double gap = FootprintGap(pose, m.At(rollout_start_ + FromSeconds(t)), m.radius);
      out.gap = std::min(out.gap, gap);
      if (gap <= 0) {
        out.contact_s = std::min(out.contact_s, t);
        break;
      }
    }
  }
  return out;
}

double LocalController::YieldScore(const PeopleGap& g) const {
  // Only a move that misses everyone counts, by how wide (beyond kEnoughGapM all the same). A
  // move that meets them later is no way out: it runs ahead of them along their way (a chase a
  // chair loses), or turns its corners into their lane. Then the chair stands, which at least
  // is plain to see.
  if (!std::isinf(g.contact_s) || g.gap <= 0) return 0.0;
  return std::min(g.gap, kEnoughGapM) + kEnoughGapM;
}

bool LocalController::RollYieldMove(const Pose2& start, const YieldMove& move, double from_s,
                                    double horizon_s, PeopleGap* gap, double* clearance) const {
  const double dt = options_.rollout_step_s;
  Pose2 pose = start;
  *gap = PeopleGap{kInfinity, kInfinity};
  *clearance = kInfinity;
  // t: since the rollout start (where `start` is); the move is at from_s + t.
  double t = 0;
  for (; from_s + t + dt <= move.move_s + 1e-9;) {
    t += dt;
    const double at = from_s + t;
    pose = pose * IntegrateTwist(at <= move.switch_s + 1e-9 ? move.first : move.then, dt);
    double c = 0;
    if (!PoseClear(pose, &c)) return false;
    *clearance = std::min(*clearance, c);
    const PeopleGap now = MovingGap(pose, start, t, t);
    gap->gap = std::min(gap->gap, now.gap);
    gap->contact_s = std::min(gap->contact_s, now.contact_s);
  }
  // Then standing where the move ended, for the rest of the horizon.
  const PeopleGap after = MovingGap(pose, start, t, std::max(t, horizon_s - from_s));
  gap->gap = std::min(gap->gap, after.gap);
  gap->contact_s = std::min(gap->contact_s, after.contact_s);
  return true;
}

std::optional<Twist> LocalController::Yield(const Pose2& start, const Twist& from) {
  const LocalControllerOptions& o = options_;
  if (!moving_) {
    yield_move_.reset();
    return std::nullopt;
  }
  const double horizon = o.yield_horizon_s;
  const double period = o.control_period_s;
  const auto ramped = [&](const Twist& to) {
    return Twist{
        Ramp(from.linear, to.linear, o.max_accel * period, o.max_decel * period),
        Ramp(from.angular, to.angular, o.max_angular_accel * period, o.max_angular_accel * period)};
  };
  // Keep to the move under way while it still misses everyone, and stand at its end.
  if (yield_move_) {
    const double elapsed = ToSeconds(rollout_start_ - yield_move_->started);
    PeopleGap gap{};
    double clearance = 0;
    const double until = std::max(horizon, yield_move_->move_s + kStandAfterS);
    if (elapsed < until && RollYieldMove(start, *yield_move_, elapsed, until, &gap, &clearance) &&
        YieldScore(gap) > 0) {
      if (elapsed >= yield_move_->move_s) return ramped(Twist{});
      return ramped(elapsed <= yield_move_->switch_s ? yield_move_->first : yield_move_->then);
    }
    yield_move_.reset();
  }
  const PeopleGap standing = MovingGap(start, start, 0.0, horizon);
  if (standing.gap > o.yield_gap_m) return std::nullopt;
  const double standing_score = YieldScore(standing);

  double best_score = -kInfinity;
  std::optional<YieldMove> best;
  // Candidates: arcs held for the whole move, and turns on the spot for a while followed by a
  // straight run (a differential drive moves sideways only by turning first).
  std::vector<YieldMove> candidates;
  for (double share : kMoveShares) {
    const double move_s = share * horizon;
    for (double sv : kSpeeds) {
      for (double sw : kTurns) {
        const Twist arc{sv * o.yield_speed, sw * o.max_turn_rate};
        if (std::abs(arc.linear) < 1e-9 && std::abs(arc.angular) < 1e-9) continue;
        candidates.push_back({arc, arc, move_s, move_s, rollout_start_});
        if (std::abs(sv) < 1e-9 || std::abs(sw) < 1e-9) continue;
        // The turn on the spot at this rate, then straight at this speed.
        for (double turn_s : kTurnFirstS) {
          candidates.push_back(
              {{0.0, arc.angular}, {arc.linear, 0.0}, turn_s, move_s, rollout_start_});
        }
      }
    }
  }
  for (const YieldMove& cand : candidates) {
    PeopleGap gap{};
    double clearance = 0;
    if (!RollYieldMove(start, cand, 0.0, std::max(horizon, cand.move_s + kStandAfterS), &gap,
                       &clearance)) {
      continue;
    }
    const double gain = YieldScore(gap) - standing_score;
    const bool reverses = cand.first.linear < 0 || cand.then.linear < 0;
    const double score = gain - (reverses ? kReversePenalty : 0.0) +
                         kClearanceWeight * std::min(clearance, o.comfort_clearance);
    if (gain < kMinGain || score <= best_score) continue;
    best_score = score;
    best = cand;
  }
  if (!best) return std::nullopt;
  yield_move_ = best;
  return ramped(best->first);
}

}  // namespace autochair::nav::planning
