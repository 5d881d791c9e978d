#pragma once

#include <optional>

#include "hw/drive_types.h"
#include "nav/core/chair_model.h"
#include "nav/core/odometry.h"
#include "nav/core/stamped.h"

namespace autochair::hw {

// Dead reckoning from the two wheels' encoder counts. Rejects samples that would mean a
// physically impossible jump, so one bad report never teleports the odom frame.
class WheelOdometry {
 public:
  explicit WheelOdometry(const nav::ChairModel& chair) : chair_(chair) {}

  // Integrates a new sample. Returns false and leaves the estimate as it was when the sample is
  // older than the previous one or implies a wheel speed above twice the chair's top speed (a
  // jump: its counts become the reference the next sample is measured from).
  bool Update(const WheelTicks& ticks);
  // Sets the estimate back to the origin (keeps the last counts as reference).
  void Reset();

  bool initialized() const { return last_.has_value(); }
  const nav::Stamped<nav::Odometry>& odometry() const { return odometry_; }
  // Wheel rim speeds measured over the last interval, m/s.
  double left_speed() const { return left_speed_; }
  double right_speed() const { return right_speed_; }
  int rejected_samples() const { return rejected_; }
  int jumps() const { return jumps_; }  // samples refused as impossible jumps

 private:
  nav::ChairModel chair_;
  std::optional<WheelTicks> last_;
  nav::Stamped<nav::Odometry> odometry_;
  double left_speed_ = 0.0;
  double right_speed_ = 0.0;
  int rejected_ = 0;
  int jumps_ = 0;
};

}  // namespace autochair::hw
