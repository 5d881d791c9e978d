#include "hw/sim/chair_dynamics.h"

#include <algorithm>
#include <cmath>

#include "nav/core/angle.h"

namespace autochair::hw::sim {
namespace {

// Below this speed the chair counts as standing still, m/s.
constexpr double kStillSpeed = 0.02;
// Turning in place by more than this swings the casters sideways, rad.
constexpr double kInPlaceSwingYaw = 0.5;

double Approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

}  // namespace

ChairDynamics::ChairDynamics(const nav::ChairModel& chair, const FactoryControllerOptions& options,
                             std::uint64_t seed, const nav::Pose2& start)
    : chair_(chair), options_(options), rng_(seed), pose_(start) {
  std::uniform_real_distribution<double> latency(options.latency_min_s, options.latency_max_s);
  latency_s_ = latency(rng_);
}

void ChairDynamics::SetJoystick(const JoystickCommand& command, double t) {
  std::uniform_real_distribution<double> jitter(-options_.latency_jitter_s,
                                                options_.latency_jitter_s);
  double apply = t + latency_s_ + jitter(rng_);
  // The controller processes commands in order: jitter never reorders them.
  if (!pending_.empty()) apply = std::max(apply, pending_.back().apply_time);
  JoystickCommand c{std::clamp(command.forward, -100, 100), std::clamp(command.turn, -100, 100)};
  pending_.push_back({apply, c});
}

void ChairDynamics::Halt(const nav::Pose2& pose) {
  pose_ = pose;
  wheel_speed_[0] = wheel_speed_[1] = 0.0;
}

void ChairDynamics::Step(double dt) {
  time_ += dt;
  while (!pending_.empty() && pending_.front().apply_time <= time_) {
    active_ = pending_.front().command;
    pending_.pop_front();
  }
  if (time_ >= next_slip_draw_) {
    std::normal_distribution<double> slip(0.0, options_.wheel_slip_sigma);
    slip_[0] = slip(rng_);
    slip_[1] = slip(rng_);
    next_slip_draw_ = time_ + options_.slip_redraw_s;
  }

  // Factory controller: deflections map to a speed and a yaw rate, then to wheel speeds,
  // scaled together so neither wheel exceeds the top speed.
  const double v = active_.forward / 100.0 * chair_.max_speed;
  const double w = active_.turn / 100.0 * chair_.max_turn_rate;
  double target[2] = {v - w * chair_.wheel_separation / 2, v + w * chair_.wheel_separation / 2};
  const double peak = std::max(std::abs(target[0]), std::abs(target[1]));
  if (peak > chair_.max_speed) {
    target[0] *= chair_.max_speed / peak;
    target[1] *= chair_.max_speed / peak;
  }
  for (int i = 0; i < 2; ++i) {
    wheel_speed_[i] = Approach(wheel_speed_[i], target[i], chair_.max_accel * dt);
    wheel_travel_[i] += wheel_speed_[i] * dt;
  }

  // Ground motion: the wheels slip a little relative to their rotation.
  const double dl = wheel_speed_[0] * dt * (1.0 + slip_[0]);
  const double dr = wheel_speed_[1] * dt * (1.0 + slip_[1]);
  const double ds = 0.5 * (dl + dr);
  double dyaw = (dr - dl) / chair_.wheel_separation;
  UpdateCasters(dyaw);
  if (swing_remaining_m_ > 0.0 && ds != 0.0) {
    const double step = std::min(std::abs(ds), swing_remaining_m_);
    dyaw += swing_yaw_per_m_ * step;
    swing_remaining_m_ -= step;
  }
  // Exact arc integration (midpoint heading) of the step.
  const double mid = pose_.yaw() + 0.5 * dyaw;
  pose_ = nav::Pose2(pose_.x() + ds * std::cos(mid), pose_.y() + ds * std::sin(mid),
                     pose_.yaw() + dyaw);
}

void ChairDynamics::UpdateCasters(double yaw_change) {
  const double speed = linear_speed();
  if (std::abs(speed) < kStillSpeed) {
    yaw_in_place_ += std::abs(yaw_change);
    return;
  }
  const int direction = speed > 0 ? +1 : -1;
  // Casters trailing the other way, or swung sideways by turning in place, swing round now.
  if (direction != caster_direction_ || yaw_in_place_ > kInPlaceSwingYaw) {
    std::uniform_real_distribution<double> amount(0.5, 1.0);
    std::bernoulli_distribution sign(0.5);
    const double swing =
        nav::DegToRad(options_.caster_swing_max_deg) * amount(rng_) * (sign(rng_) ? 1.0 : -1.0);
    swing_remaining_m_ = options_.caster_swing_distance;
    swing_yaw_per_m_ = swing / options_.caster_swing_distance;
  }
  caster_direction_ = direction;
  yaw_in_place_ = 0.0;
}

WheelTicks ChairDynamics::ticks() const {
  const double per_tick = chair_.metres_per_tick();
  WheelTicks t;
  t.stamp = nav::TimeFromSeconds(time_);
  t.left = static_cast<std::int64_t>(std::floor(wheel_travel_[0] / per_tick));
  t.right = static_cast<std::int64_t>(std::floor(wheel_travel_[1] / per_tick));
  return t;
}

}  // namespace autochair::hw::sim
