#include "hw/driver/encoder_monitor.h"

#include <cmath>
#include <cstdio>

namespace autochair::hw {

void EncoderMonitor::Update(nav::Time now, const JoystickCommand& commanded,
                            const std::optional<WheelTicks>& ticks, bool jumped) {
  // The rim speeds the deflection asks for, as the driver maps them (hw/driver).
  const double v = commanded.forward / 100.0 * chair_.max_speed;
  const double w = commanded.turn / 100.0 * chair_.max_turn_rate;
  const double half = chair_.wheel_separation / 2;
  const double expected[2] = {v - w * half, v + w * half};
  bool counted[2] = {false, false};
  if (ticks) {
    if (last_) {
      counted[0] = ticks->left != last_->left;
      counted[1] = ticks->right != last_->right;
    }
    last_ = ticks;
  }
  for (int i = 0; i < 2; ++i) {
    if (counted[i]) frozen_[i] = false;
    if (counted[i] || std::abs(expected[i]) < options_.min_wheel_speed || !ok_at_[i]) {
      ok_at_[i] = now;
    }
    if (nav::ToSeconds(now - *ok_at_[i]) > options_.frozen_after_s) frozen_[i] = true;
  }
  if (jumped) last_jump_ = now;
  jumping_ = last_jump_ && nav::ToSeconds(now - *last_jump_) < options_.jump_hold_s;
}

void EncoderMonitor::AddFaults(DriveStatus& status) const {
  auto add = [&](DriveFault fault, const std::string& why) {
    status.faults.push_back(fault);
    status.detail += (status.detail.empty() ? "" : "; ") + why;
  };
  if (frozen()) {
    const char* which = frozen_[0] && frozen_[1] ? "both wheel encoders"
                        : frozen_[0]             ? "the left wheel encoder"
                                                 : "the right wheel encoder";
    char why[160];
    std::snprintf(why, sizeof why,
                  "%s stopped counting while the chair was driven (for more than %.1f s)", which,
                  options_.frozen_after_s);
    add(DriveFault::kEncoderFrozen, why);
  }
  if (jumping_) {
    add(DriveFault::kEncoderJump,
        "a wheel encoder jumped by more than the wheel can turn (counts refused)");
  }
}

}  // namespace autochair::hw
