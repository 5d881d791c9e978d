#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/core/time.h"
#include "nav/core/twist.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"

namespace autochair::nav::executive {

// The safety gate's limits. There is deliberately no field that turns the gate or any of its
// checks off: every limit has a finite range, Validate() refuses values outside it (zero or
// negative ages, zero deceleration, ...), and Gate() stops the chair while its options are
// invalid. A site that wants a more permissive chair can only move limits within their ranges.
struct SafetyGateOptions {
  double max_camera_age_s = 0.3;        // an older camera frame is stale: stop, s
  double max_odometry_age_s = 0.2;      // an older odometry reading is stale: stop, s
  double max_localization_age_s = 1.0;  // an older localization fix is stale: stop, s
  double latency_s = 0.4;      // worst command latency of the drive (factory 100..400 ms), s
  double braking_decel = 0.6;  // deceleration assumed when braking, m/s^2
  double angular_braking_decel = 1.5;    // yaw deceleration assumed when braking, rad/s^2
  double footprint_padding = 0.03;       // margin around the chair's rectangle, m
  double near_obstacle_distance = 0.2;   // closer than this to an obstacle is "near", m
  double near_obstacle_speed = 0.3;      // speed cap when near an obstacle, m/s
  double near_obstacle_turn_rate = 0.6;  // yaw rate cap when near an obstacle, rad/s
  double max_speed = 1.6;                // never command faster than this, m/s
  double max_turn_rate = 1.5;            // never command a faster yaw rate, rad/s

  template <class V>
  void VisitFields(V& v) {
    v.Field("max_camera_age_s", max_camera_age_s, "older camera frames stop the chair, s",
            Range{0.02, 2.0});
    v.Field("max_odometry_age_s", max_odometry_age_s, "older odometry stops the chair, s",
            Range{0.02, 2.0});
    v.Field("max_localization_age_s", max_localization_age_s,
            "older localization stops the chair, s", Range{0.05, 5.0});
    v.Field("latency_s", latency_s, "assumed worst command latency of the drive, s",
            Range{0.05, 1.5});
    v.Field("braking_decel", braking_decel, "assumed braking deceleration, m/s^2", Range{0.1, 3.0});
    v.Field("angular_braking_decel", angular_braking_decel,
            "assumed yaw braking deceleration, rad/s^2", Range{0.2, 10.0});
    v.Field("footprint_padding", footprint_padding, "margin around the chair's rectangle, m",
            Range{0.0, 0.3});
    v.Field("near_obstacle_distance", near_obstacle_distance,
            "clearance below which speed is capped, m", Range{0.05, 3.0});
    v.Field("near_obstacle_speed", near_obstacle_speed, "speed cap near obstacles, m/s",
            Range{0.05, 1.0});
    v.Field("near_obstacle_turn_rate", near_obstacle_turn_rate,
            "yaw rate cap near obstacles, rad/s", Range{0.1, 2.0});
    v.Field("max_speed", max_speed, "absolute speed cap, m/s", Range{0.1, 3.0});
    v.Field("max_turn_rate", max_turn_rate, "absolute yaw rate cap, rad/s", Range{0.1, 4.0});
  }
  // Every field within its range, and the near-obstacle caps no faster than the absolute caps.
  Status Validate() const;
};

// Why the gate let a command through, limited it or zeroed it. Stable codes (SafetyReasonCode)
// for telemetry and the UI; the verdict's message is for the rider.
enum class SafetyReason {
  kOk,                   // passed unchanged
  kEstop,                // e-stop latched: zero
  kInvalidOptions,       // the gate's own options are invalid: zero
  kInvalidInput,         // non-finite command or pose, bad footprint: zero
  kStaleCamera,          // camera frame too old or never received: zero
  kStaleOdometry,        // odometry too old or never received: zero
  kStaleLocalization,    // localization too old or never received: zero
  kNoCostmap,            // no local costmap to check against: zero
  kObstacleAhead,        // the footprint would touch an obstacle within the stopping distance
  kLimitedSlowZone,      // speed capped by a slow zone (zero in a zone whose cap is zero)
  kLimitedNearObstacle,  // speed capped near an obstacle
  kLimitedMaxSpeed,      // speed capped to the absolute limits
};
// "ok", "estop", "invalid_options", "invalid_input", "stale_camera", "stale_odometry",
// "stale_localization", "no_costmap", "obstacle_ahead", "limited_slow_zone",
// "limited_near_obstacle", "limited_max_speed".
std::string_view SafetyReasonCode(SafetyReason reason);

// Everything the gate looks at, all in one tick. Stamps are capture times; nullopt means the
// input was never received, which stops the chair like a stale one.
struct SafetyInput {
  Twist command;  // what the controller or the rider asks for
  Time now{};
  bool estop_latched = false;
  std::optional<Time> camera_stamp;
  std::optional<Time> odometry_stamp;
  std::optional<Time> localization_stamp;
  Twist velocity;    // measured (odometry): a faster chair needs a longer stopping distance
  Pose2 map_T_base;  // the chair in the costmap's frame
  const costmap::Costmap* local_costmap = nullptr;  // not owned; lethal cells are obstacles
  costmap::Footprint footprint;                     // the chair's rectangle, unpadded
  std::optional<double> zone_speed_limit;           // slow zone cap at the chair, m/s
};

struct SafetyVerdict {
  Twist command;  // what to send to the driver: the request, a limited one, or zero
  SafetyReason reason = SafetyReason::kOk;
  std::string message;             // for the rider; empty when ok
  double stopping_distance_m = 0;  // checked along the commanded arc, m
  double clearance_m = std::numeric_limits<double>::infinity();  // footprint to nearest lethal

  std::string_view code() const { return SafetyReasonCode(reason); }
  // True when the gate zeroed a non-zero request.
  bool stopped() const;
};

// The last stage before the driver; a pure function of its input. In order: e-stop, own options,
// input sanity, input ages, costmap presence stop at once; then speed caps (absolute, slow
// zone, near an obstacle) scale v and w together, which keeps the commanded arc; then the
// footprint (padded) is swept along that arc for the stopping distance
//   d = v * latency + v^2 / (2 * braking_decel)   (and the same in yaw for turning)
// with v the faster of the command and the measured speed; a lethal cell in the sweep zeroes
// the command. "In the sweep" normally means within the padding of the rectangle. A chair that
// is already closer than the padding to something (it stopped against a wall) may still make
// any motion that brings it no closer to anything than it already is, so it can back or turn
// away and is never trapped; no motion may bring a new cell into the unpadded rectangle or push
// a cell already inside it deeper. Unknown cells are not obstacles: the camera cannot see
// behind the chair.
SafetyVerdict Gate(const SafetyInput& input, const SafetyGateOptions& options);

}  // namespace autochair::nav::executive
