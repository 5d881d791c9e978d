#include "hw/driver/wheel_odometry.h"

#include <cmath>

namespace autochair::hw {

bool WheelOdometry::Update(const WheelTicks& ticks) {
  if (!last_) {
    last_ = ticks;
    odometry_.stamp = ticks.stamp;
    return true;
  }
  const double dt = nav::ToSeconds(ticks.stamp - last_->stamp);
  if (dt < 0.0) {
    ++rejected_;
    return false;
  }
  const double per_tick = chair_.metres_per_tick();
  const double dl = static_cast<double>(ticks.left - last_->left) * per_tick;
  const double dr = static_cast<double>(ticks.right - last_->right) * per_tick;
  // An encoder cannot move faster than the wheel can turn (2x top speed leaves room for noise);
  // a same-time sample must not move at all.
  const double limit = 2.0 * chair_.max_speed * dt + 2.0 * per_tick;
  if (std::abs(dl) > limit || std::abs(dr) > limit) {
    ++rejected_;
    ++jumps_;
    // The jumped counts become the reference: a counter that jumped and counts on from there
    // costs one sample, not every later one (which would each look like the same jump).
    last_ = ticks;
    return false;
  }
  const double ds = 0.5 * (dl + dr);
  const double dyaw = (dr - dl) / chair_.wheel_separation;
  const nav::Pose2& p = odometry_.value.odom_T_base;
  const double mid = p.yaw() + 0.5 * dyaw;
  odometry_.value.odom_T_base =
      nav::Pose2(p.x() + ds * std::cos(mid), p.y() + ds * std::sin(mid), p.yaw() + dyaw);
  odometry_.value.distance_m += std::abs(ds);
  if (dt > 0.0) {
    left_speed_ = dl / dt;
    right_speed_ = dr / dt;
    odometry_.value.velocity = nav::Twist{ds / dt, dyaw / dt};
  }
  odometry_.stamp = ticks.stamp;
  last_ = ticks;
  return true;
}

void WheelOdometry::Reset() {
  odometry_.value = nav::Odometry{};
  left_speed_ = right_speed_ = 0.0;
}

}  // namespace autochair::hw
