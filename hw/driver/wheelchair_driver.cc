#include "hw/driver/wheelchair_driver.h"

#include <algorithm>
#include <cmath>

namespace autochair::hw {

void WheelchairDriver::ResetLoop() {
  integral_[0] = integral_[1] = 0.0;
  last_error_[0] = last_error_[1] = 0.0;
  last_update_.reset();
}

JoystickCommand WheelchairDriver::Update(const std::optional<nav::Stamped<nav::Twist>>& command,
                                         double measured_left, double measured_right,
                                         nav::Time now) {
  timed_out_ = !command || command->Age(now) > nav::FromSeconds(options_.command_timeout_s) ||
               command->Age(now) < nav::Duration::zero();
  if (timed_out_ || command->value.IsZero()) {
    ResetLoop();
    return {};
  }
  const double dt = last_update_ ? nav::ToSeconds(now - *last_update_) : 0.0;
  last_update_ = now;

  const nav::Twist& t = command->value;
  const double half = chair_.wheel_separation / 2;
  const double desired[2] = {t.linear - t.angular * half, t.linear + t.angular * half};
  const double measured[2] = {measured_left, measured_right};
  double wheel[2];
  for (int i = 0; i < 2; ++i) {
    const double error = desired[i] - measured[i];
    // Correct only near steady state: during a ramp the error is the controller's latency and
    // acceleration limit, which feed-forward already accounts for; correcting it overshoots.
    const bool near = std::abs(error) < options_.correct_below;
    if (dt > 0.0 && near) {
      integral_[i] = std::clamp(integral_[i] + options_.ki * error * dt, -options_.integral_limit,
                                options_.integral_limit);
    }
    const double derivative = dt > 0.0 ? (error - last_error_[i]) / dt : 0.0;
    last_error_[i] = error;
    wheel[i] =
        desired[i] + integral_[i] + (near ? options_.kp * error + options_.kd * derivative : 0.0);
  }
  // Back to the controller's (speed, yaw rate) and then to deflections.
  const double v = 0.5 * (wheel[0] + wheel[1]);
  const double w = (wheel[1] - wheel[0]) / chair_.wheel_separation;
  JoystickCommand out;
  out.forward = static_cast<int>(std::lround(std::clamp(v / chair_.max_speed, -1.0, 1.0) * 100));
  out.turn = static_cast<int>(std::lround(std::clamp(w / chair_.max_turn_rate, -1.0, 1.0) * 100));
  return out;
}

}  // namespace autochair::hw
