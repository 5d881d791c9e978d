#pragma once

#include <optional>
#include <string>

#include "hw/drive_types.h"
#include "nav/core/chair_model.h"
#include "nav/core/time.h"

namespace autochair::hw {

struct EncoderMonitorOptions {
  // A wheel the joystick asks to turn at least min_wheel_speed that has not counted for this
  // long is frozen. The factory controller's latency (up to 0.4 s) and its acceleration limit
  // (0.8 m/s^2 reaches 0.15 m/s in 0.2 s) come first; one count is 0.3 mm of rim. s.
  double frozen_after_s = 1.0;
  // Below this expected rim speed a wheel may stand still (the inner wheel of a tight curve,
  // the controller's dead band). m/s.
  double min_wheel_speed = 0.15;
  // An impossible jump of the counts stays a fault this long after the last one, s.
  double jump_hold_s = 2.0;
};

// Watches the wheel encoders against what the chair is told to do: a wheel commanded to move
// whose count stands still (a frozen encoder, a broken cable, a board repeating old counts) and
// counts that jump (the odometry refuses them). Either becomes a drive fault, which zeroes the
// output. A frozen wheel stays a fault until its count moves again (with the output at zero it
// will not move by itself: the chair stays stopped); a jump clears jump_hold_s after the last.
class EncoderMonitor {
 public:
  explicit EncoderMonitor(const nav::ChairModel& chair, EncoderMonitorOptions options = {})
      : chair_(chair), options_(options) {}

  // Once per tick: `commanded` is the deflection in force (the last one sent), `ticks` the
  // counts read this tick (if any), `jumped` whether the odometry refused them as a jump.
  void Update(nav::Time now, const JoystickCommand& commanded,
              const std::optional<WheelTicks>& ticks, bool jumped);

  // Appends the active faults (kEncoderFrozen, kEncoderJump) and their reasons to `status`.
  void AddFaults(DriveStatus& status) const;
  bool frozen() const { return frozen_[0] || frozen_[1]; }
  bool jumping() const { return jumping_; }

 private:
  nav::ChairModel chair_;
  EncoderMonitorOptions options_;
  std::optional<WheelTicks> last_;     // the newest counts read
  std::optional<nav::Time> ok_at_[2];  // last time each wheel counted or was not asked to move
  bool frozen_[2] = {false, false};
  std::optional<nav::Time> last_jump_;
  bool jumping_ = false;
};

}  // namespace autochair::hw
