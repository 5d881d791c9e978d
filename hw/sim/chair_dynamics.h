#pragma once

#include <cstdint>
#include <deque>
#include <random>

#include "hw/drive_types.h"
#include "nav/core/chair_model.h"
#include "nav/core/options.h"
#include "nav/core/pose2.h"

namespace autochair::hw::sim {

// The chair's factory controller and the physical effects the spec lists, beyond ChairModel.
struct FactoryControllerOptions {
  double latency_min_s = 0.10;         // command latency, drawn once per run from [min, max], s
  double latency_max_s = 0.40;         // s
  double latency_jitter_s = 0.02;      // per-command jitter, uniform in [-j, +j], s
  double caster_swing_distance = 0.3;  // travel over which the casters swing round, m
  double caster_swing_max_deg = 8.0;   // largest yaw the swing causes, degrees
  double wheel_slip_sigma = 0.01;      // relative ground-vs-wheel speed noise per wheel
  double slip_redraw_s = 0.1;          // how often the slip factors are redrawn, s

  template <class V>
  void VisitFields(V& v) {
    v.Field("latency_min_s", latency_min_s, "shortest command latency, s", nav::Range{0, 2});
    v.Field("latency_max_s", latency_max_s, "longest command latency, s", nav::Range{0, 2});
    v.Field("latency_jitter_s", latency_jitter_s, "per-command jitter, s", nav::Range{0, 0.2});
    v.Field("caster_swing_distance", caster_swing_distance, "caster swing travel, m",
            nav::Range{0.01, 2});
    v.Field("caster_swing_max_deg", caster_swing_max_deg, "largest caster swing yaw, degrees",
            nav::Range{0, 45});
    v.Field("wheel_slip_sigma", wheel_slip_sigma, "relative wheel slip noise", nav::Range{0, 0.2});
    v.Field("slip_redraw_s", slip_redraw_s, "slip redraw period, s", nav::Range{0.001, 10});
  }
  nav::Status Validate() const {
    if (latency_min_s > latency_max_s) {
      return nav::Status::Error("invalid_config", "latency_min_s exceeds latency_max_s");
    }
    return nav::Status::Ok();
  }
};

// A differential-drive power chair behind its factory controller: joystick deflections in
// (after a latency), wheel speeds limited in speed and acceleration, caster swing after a
// change of travel direction, wheel slip, and encoders. Deterministic for a seed.
class ChairDynamics {
 public:
  ChairDynamics(const nav::ChairModel& chair, const FactoryControllerOptions& options,
                std::uint64_t seed, const nav::Pose2& start);

  // The joystick as the controller receives it at time t (s); it acts after the latency.
  void SetJoystick(const JoystickCommand& command, double t);
  // Advances the physics from the current time by dt (s).
  void Step(double dt);
  // Puts the chair back at `pose` with its wheels stopped (used after a contact).
  void Halt(const nav::Pose2& pose);

  const nav::Pose2& pose() const { return pose_; }
  double time() const { return time_; }
  double left_speed() const { return wheel_speed_[0]; }   // wheel rim speed, m/s
  double right_speed() const { return wheel_speed_[1]; }  // m/s
  double linear_speed() const { return 0.5 * (wheel_speed_[0] + wheel_speed_[1]); }
  double latency_s() const { return latency_s_; }
  // Fault injection (the latency swinging mid-run): commands sent from now on act after
  // `latency_s`; ones already pending keep their time (the controller never reorders).
  void set_latency_s(double latency_s) { latency_s_ = latency_s; }
  // Cumulative encoder counts (from wheel rotation, not ground travel: slip is invisible).
  WheelTicks ticks() const;

 private:
  struct Pending {
    double apply_time;
    JoystickCommand command;
  };
  void UpdateCasters(double yaw_change);

  nav::ChairModel chair_;
  FactoryControllerOptions options_;
  std::mt19937_64 rng_;
  double latency_s_;
  double time_ = 0.0;
  nav::Pose2 pose_;
  std::deque<Pending> pending_;
  JoystickCommand active_;
  double wheel_speed_[2] = {0, 0};   // m/s at the rim
  double wheel_travel_[2] = {0, 0};  // rim travel, m (what the encoders count)
  double slip_[2] = {0, 0};
  double next_slip_draw_ = 0.0;
  // Casters: the direction they trail in (+1 forward, -1 reverse), yaw turned in place since
  // the last translation, and the swing in progress.
  int caster_direction_ = +1;
  double yaw_in_place_ = 0.0;
  double swing_remaining_m_ = 0.0;
  double swing_yaw_per_m_ = 0.0;
};

}  // namespace autochair::hw::sim
