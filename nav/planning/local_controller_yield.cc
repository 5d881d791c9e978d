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
// The move is held for this share of the horizon, then the chair stands there.
constexpr double kMoveShare = 0.5;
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

std::optional<Twist> LocalController::Yield(const Pose2& start, const Twist& from) const {
  const LocalControllerOptions& o = options_;
  if (!moving_) return std::nullopt;
  const double horizon = o.yield_horizon_s;
  const PeopleGap standing = MovingGap(start, start, 0.0, horizon);
  if (standing.gap > o.yield_gap_m) return std::nullopt;
  const double standing_score = YieldScore(standing);

  const double dt = o.rollout_step_s;
  const double move_s = kMoveShare * horizon;
  double best_score = -kInfinity;
  std::optional<Twist> best;
  // Candidates: arcs held for the whole move, and turns on the spot for a while followed by a
  // straight run (a differential drive moves sideways only by turning first).
  struct Candidate {
    Twist first, then;
    double switch_s;
  };
  std::vector<Candidate> candidates;
  for (double sv : kSpeeds) {
    for (double sw : kTurns) {
      const Twist arc{sv * o.yield_speed, sw * o.max_turn_rate};
      if (std::abs(arc.linear) < 1e-9 && std::abs(arc.angular) < 1e-9) continue;
      candidates.push_back({arc, arc, move_s});
      if (std::abs(sv) < 1e-9 || std::abs(sw) < 1e-9) continue;
      // The turn on the spot at this rate, then straight at this speed.
      for (double turn_s : kTurnFirstS) {
        candidates.push_back({{0.0, arc.angular}, {arc.linear, 0.0}, turn_s});
      }
    }
  }
  for (const Candidate& cand : candidates) {
    Pose2 pose = start;
    PeopleGap gap{kInfinity, kInfinity};
    double clearance = kInfinity;
    bool clear = true;
    for (double t = dt; t <= move_s + 1e-9 && clear; t += dt) {
      pose = pose * IntegrateTwist(t <= cand.switch_s + 1e-9 ? cand.first : cand.then, dt);
      double c = 0;
      clear = PoseClear(pose, &c);
      clearance = std::min(clearance, c);
      const PeopleGap now = MovingGap(pose, start, t, t);
      gap.gap = std::min(gap.gap, now.gap);
      gap.contact_s = std::min(gap.contact_s, now.contact_s);
    }
    if (!clear) continue;
    // Then standing where the move ended, for the rest of the horizon.
    const PeopleGap after = MovingGap(pose, start, move_s, horizon);
    gap.gap = std::min(gap.gap, after.gap);
    gap.contact_s = std::min(gap.contact_s, after.contact_s);
    const double gain = YieldScore(gap) - standing_score;
    const bool reverses = cand.first.linear < 0 || cand.then.linear < 0;
    const double score = gain - (reverses ? kReversePenalty : 0.0) +
                         kClearanceWeight * std::min(clearance, o.comfort_clearance);
    if (gain < kMinGain || score <= best_score) continue;
    best_score = score;
    best = cand.first;
  }
  if (!best) return std::nullopt;
  const double period = o.control_period_s;
  return Twist{Ramp(from.linear, best->linear, o.max_accel * period, o.max_decel * period),
               Ramp(from.angular, best->angular, o.max_angular_accel * period,
                    o.max_angular_accel * period)};
}

}  // namespace autochair::nav::planning
