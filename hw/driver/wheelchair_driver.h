#pragma once

#include <optional>

#include "hw/drive_types.h"
#include "nav/core/chair_model.h"
#include "nav/core/options.h"
#include "nav/core/stamped.h"
#include "nav/core/twist.h"

namespace autochair::hw {

struct DriverOptions {
  double command_timeout_s = 0.3;  // no velocity command for this long => zero output, s
  double kp = 0.3;                 // proportional gain on wheel speed error, (m/s) per (m/s)
  double ki = 0.6;                 // integral gain, (m/s) per (m)
  double kd = 0.0;                 // derivative gain, (m/s) per (m/s^2)
  double integral_limit = 0.3;     // bound of each wheel's integral correction, m/s
  double correct_below = 0.1;      // P/I/D act only while |error| is below this, m/s

  template <class V>
  void VisitFields(V& v) {
    v.Field("command_timeout_s", command_timeout_s, "zero the output after this silence, s",
            nav::Range{0.05, 1.0});
    v.Field("kp", kp, "wheel speed PID proportional gain", nav::Range{0, 5});
    v.Field("ki", ki, "wheel speed PID integral gain, 1/s", nav::Range{0, 5});
    v.Field("kd", kd, "wheel speed PID derivative gain, s", nav::Range{0, 1});
    v.Field("integral_limit", integral_limit, "integral correction bound, m/s", nav::Range{0, 1.6});
    v.Field("correct_below", correct_below, "PID corrects only below this error, m/s",
            nav::Range{0, 1.6});
  }
};

// Turns velocity commands into joystick deflections for the chair's factory controller, 10 Hz.
// Feed-forward maps the command through the controller's nominal response; a PID loop on the
// two measured wheel speeds removes what slip and calibration leave. No command for
// command_timeout_s (or a zero command) gives zero deflection and clears the loop's memory.
class WheelchairDriver {
 public:
  WheelchairDriver(const nav::ChairModel& chair, const DriverOptions& options)
      : chair_(chair), options_(options) {}

  // `command`: the newest velocity command (nullopt if none ever); measured wheel rim speeds
  // (m/s) from odometry; `now` the tick time.
  JoystickCommand Update(const std::optional<nav::Stamped<nav::Twist>>& command,
                         double measured_left, double measured_right, nav::Time now);

  bool timed_out() const { return timed_out_; }

 private:
  void ResetLoop();

  nav::ChairModel chair_;
  DriverOptions options_;
  double integral_[2] = {0, 0};
  double last_error_[2] = {0, 0};
  std::optional<nav::Time> last_update_;
  bool timed_out_ = true;
};

}  // namespace autochair::hw
