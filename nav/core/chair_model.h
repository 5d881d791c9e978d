#pragma once

#include <Eigen/Core>
#include <array>

#include "nav/core/options.h"

namespace autochair::nav {

// The chair's geometry and drive limits, shared by the simulator, the driver and the planners.
// Defaults: the ADA reference chair, mid-wheel drive.
struct ChairModel {
  double length = 1.07;             // footprint length, m
  double width = 0.66;              // footprint width, m
  double footprint_center_x = 0.0;  // footprint centre ahead of the drive axle, m
                                    // (0 mid-wheel drive; 0.35 rear-wheel drive)
  double height = 1.45;             // chair plus rider, m: lower overhangs block it
  double wheel_separation = 0.56;   // between the drive wheels' contact points, m
  double wheel_radius = 0.17;       // m
  int ticks_per_turn = 4096;        // encoder ticks per wheel revolution
  double max_speed = 1.6;           // top speed of the factory controller, m/s
  double max_turn_rate = 1.5;       // yaw rate at full turn deflection, rad/s
  double max_accel = 0.8;           // wheel acceleration limit, m/s^2

  template <class V>
  void VisitFields(V& v) {
    v.Field("length", length, "footprint length, m", Range{0.3, 2.0});
    v.Field("width", width, "footprint width, m", Range{0.3, 1.5});
    v.Field("footprint_center_x", footprint_center_x,
            "footprint centre ahead of the drive axle, m (0.35 = rear-wheel drive)",
            Range{-1.0, 1.0});
    v.Field("height", height, "chair plus rider height, m", Range{0.5, 2.5});
    v.Field("wheel_separation", wheel_separation, "drive wheel separation, m", Range{0.2, 1.5});
    v.Field("wheel_radius", wheel_radius, "drive wheel radius, m", Range{0.05, 0.5});
    v.Field("ticks_per_turn", ticks_per_turn, "encoder ticks per wheel turn", Range{16, 1 << 20});
    v.Field("max_speed", max_speed, "top speed, m/s", Range{0.1, 3.0});
    v.Field("max_turn_rate", max_turn_rate, "yaw rate at full turn, rad/s", Range{0.1, 4.0});
    v.Field("max_accel", max_accel, "wheel acceleration limit, m/s^2", Range{0.1, 5.0});
  }
  Status Validate() const {
    if (wheel_separation > width) {
      return Status::Error("invalid_config", "wheel_separation is wider than the footprint");
    }
    return Status::Ok();
  }

  // Footprint corners in the base frame, counter-clockwise from front-left.
  std::array<Eigen::Vector2d, 4> FootprintCorners() const {
    const double f = footprint_center_x + length / 2, b = footprint_center_x - length / 2;
    const double l = width / 2;
    return {Eigen::Vector2d(f, l), Eigen::Vector2d(b, l), Eigen::Vector2d(b, -l),
            Eigen::Vector2d(f, -l)};
  }
  // Radius of the largest circle about the axle inside the footprint, m.
  double InscribedRadius() const;
  // Radius of the smallest circle about the axle containing the footprint, m.
  double CircumscribedRadius() const;
  double metres_per_tick() const;
};

}  // namespace autochair::nav
