#include "nav/executive/safety_gate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "nav/core/option_ranges.h"
#include "nav/core/twist_motion.h"

namespace autochair::nav::executive {
namespace {

using costmap::Costmap;
using costmap::Footprint;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Distances compare with this slack so that sliding along a wall is not "getting closer", m.
constexpr double kSlack = 1e-6;

SafetyVerdict Stop(SafetyReason reason, std::string message) {
  SafetyVerdict v;
  v.reason = reason;
  v.message = std::move(message);
  return v;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

// Nullopt when the stamp is fresh, else the rider's message. A stamp from the future by more
// than the limit means the clocks disagree, which is as bad as stale.
std::optional<std::string> AgeProblem(const std::optional<Time>& stamp, Time now, double limit_s,
                                      const char* what) {
  if (!stamp) return std::string("Stopped: no ") + what + " yet.";
  const double age = ToSeconds(now - *stamp);
  if (age > limit_s || age < -limit_s) {
    return std::string("Stopped: the ") + what + " is late (" + Seconds(age) + " old).";
  }
  return std::nullopt;
}

bool Finite(const Twist& t) { return std::isfinite(t.linear) && std::isfinite(t.angular); }
bool Finite(const Pose2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}
bool Sane(const Footprint& f) {
  return std::isfinite(f.front) && std::isfinite(f.back) && std::isfinite(f.half_width) &&
         f.front > f.back && f.half_width > 0;
}

// The factor (<= 1) that brings |value| down to limit.
double CapFactor(double limit, double value) {
  const double a = std::abs(value);
  return a > limit ? limit / a : 1.0;
}

// Signed distance from a base-frame point to the rectangle: positive outside, negative inside, m.
double SignedDistance(const Footprint& f, const Eigen::Vector2d& q) {
  const double dx = std::max(f.back - q.x(), q.x() - f.front);
  const double dy = std::abs(q.y()) - f.half_width;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  return outside + std::min(std::max(dx, dy), 0.0);
}

// Centres of the lethal cells within `radius` of `centre` (map frame).
std::vector<Eigen::Vector2d> LethalCellsNear(const Costmap& map, const Eigen::Vector2d& centre,
                                             double radius) {
  std::vector<Eigen::Vector2d> cells;
  const Eigen::Vector2d r(radius, radius);
  const CellIndex lo = map.WorldToCellUnchecked(centre - r);
  const CellIndex hi = map.WorldToCellUnchecked(centre + r);
  const int x0 = std::max(lo.x, 0), x1 = std::min(hi.x, map.width() - 1);
  const int y0 = std::max(lo.y, 0), y1 = std::min(hi.y, map.height() - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (map.at({x, y}) != costmap::kLethalCost) continue;
      const Eigen::Vector2d c = map.CellCenter({x, y});
      if ((c - centre).squaredNorm() <= radius * radius) cells.push_back(c);
    }
  }
  return cells;
}

// Braking distance after the latency at speed v with deceleration a.
double StoppingDistance(double v, double latency, double a) {
  return std::abs(v) * latency + v * v / (2.0 * a);
}

// The faster of the commanded and the measured rate when they have the same sign.
double FasterSameWay(double commanded, double measured) {
  const bool same_way = commanded * measured > 0;
  return same_way ? std::max(std::abs(commanded), std::abs(measured)) : std::abs(commanded);
}

}  // namespace

Status SafetyGateOptions::Validate() const {
  if (Status s = CheckOptionRanges(*this); !s.ok()) return s;
  if (near_obstacle_speed > max_speed) {
    return Status::Error("invalid_config", "near_obstacle_speed exceeds max_speed");
  }
  if (near_obstacle_turn_rate > max_turn_rate) {
    return Status::Error("invalid_config", "near_obstacle_turn_rate exceeds max_turn_rate");
  }
  return Status::Ok();
}

std::string_view SafetyReasonCode(SafetyReason reason) {
  switch (reason) {
    case SafetyReason::kOk:
      return "ok";
    case SafetyReason::kEstop:
      return "estop";
    case SafetyReason::kInvalidOptions:
      return "invalid_options";
    case SafetyReason::kInvalidInput:
      return "invalid_input";
    case SafetyReason::kStaleCamera:
      return "stale_camera";
    case SafetyReason::kStaleOdometry:
      return "stale_odometry";
    case SafetyReason::kStaleLocalization:
      return "stale_localization";
    case SafetyReason::kNoCostmap:
      return "no_costmap";
    case SafetyReason::kObstacleAhead:
      return "obstacle_ahead";
    case SafetyReason::kLimitedSlowZone:
      return "limited_slow_zone";
    case SafetyReason::kLimitedNearObstacle:
      return "limited_near_obstacle";
    case SafetyReason::kLimitedMaxSpeed:
      return "limited_max_speed";
  }
  return "unknown";
}

bool SafetyVerdict::stopped() const {
  switch (reason) {
    case SafetyReason::kOk:
    case SafetyReason::kLimitedNearObstacle:
    case SafetyReason::kLimitedMaxSpeed:
      return false;
    case SafetyReason::kLimitedSlowZone:
      return command.IsZero();  // a zone whose cap is zero
    default:
      return true;
  }
}

SafetyVerdict Gate(const SafetyInput& in, const SafetyGateOptions& options) {
  if (in.estop_latched) return Stop(SafetyReason::kEstop, "Stopped: the emergency stop is on.");
  if (Status s = options.Validate(); !s.ok()) {
    return Stop(SafetyReason::kInvalidOptions,
                "Stopped: the safety settings are invalid (" + s.message() + ").");
  }
  if (!Finite(in.command) || !Finite(in.map_T_base) || !Finite(in.velocity) ||
      !Sane(in.footprint) || (in.zone_speed_limit && !std::isfinite(*in.zone_speed_limit))) {
    return Stop(SafetyReason::kInvalidInput, "Stopped: invalid motion request.");
  }
  if (auto p = AgeProblem(in.camera_stamp, in.now, options.max_camera_age_s, "camera image")) {
    return Stop(SafetyReason::kStaleCamera, *p);
  }
  if (auto p =
          AgeProblem(in.odometry_stamp, in.now, options.max_odometry_age_s, "wheel odometry")) {
    return Stop(SafetyReason::kStaleOdometry, *p);
  }
  if (auto p = AgeProblem(in.localization_stamp, in.now, options.max_localization_age_s,
                          "position fix")) {
    return Stop(SafetyReason::kStaleLocalization, *p);
  }
  const Costmap* map = in.local_costmap;
  if (map == nullptr || map->width() == 0 || map->height() == 0) {
    return Stop(SafetyReason::kNoCostmap, "Stopped: no obstacle map.");
  }
  if (in.command.IsZero()) return SafetyVerdict{};

  // Caps that scale v and w together, so the chair keeps to the requested arc.
  double scale = 1.0;
  SafetyReason limited = SafetyReason::kOk;
  auto cap = [&](double factor, SafetyReason why) {
    if (factor < scale) {
      scale = factor;
      limited = why;
    }
  };
  cap(CapFactor(options.max_speed, in.command.linear), SafetyReason::kLimitedMaxSpeed);
  cap(CapFactor(options.max_turn_rate, in.command.angular), SafetyReason::kLimitedMaxSpeed);
  if (in.zone_speed_limit) {
    const double zone = std::max(0.0, *in.zone_speed_limit);
    // A zone that allows no speed stops turning on the spot too.
    cap(zone == 0.0 ? 0.0 : CapFactor(zone, in.command.linear), SafetyReason::kLimitedSlowZone);
  }
  if (scale == 0.0) {
    SafetyVerdict v = Stop(limited, "Stopped: this zone does not allow driving.");
    return v;
  }

  const Footprint& fp = in.footprint;
  const double res = map->resolution();
  // A cell counts when its centre lies within the padded rectangle grown by half a cell, as in
  // costmap::FootprintCost.
  const double threshold = options.footprint_padding + res / 2;
  const double circumscribed = fp.CircumscribedRadius();

  // Gather once for the largest sweep (caps below only shorten it) and the near zone.
  auto sweep_time = [&](const Twist& cmd, double* distance) {
    const double v = FasterSameWay(cmd.linear, in.velocity.linear);
    const double w = FasterSameWay(cmd.angular, in.velocity.angular);
    *distance = StoppingDistance(v, options.latency_s, options.braking_decel);
    const double angle = StoppingDistance(w, options.latency_s, options.angular_braking_decel);
    double t = 0.0;
    if (cmd.linear != 0.0) t = std::max(t, *distance / std::abs(cmd.linear));
    if (cmd.angular != 0.0) t = std::max(t, angle / std::abs(cmd.angular));
    return t;
  };
  Twist cmd{in.command.linear * scale, in.command.angular * scale};
  double distance = 0.0;
  double duration = sweep_time(cmd, &distance);
  const double reach = std::max(std::abs(cmd.linear) * duration, options.near_obstacle_distance);
  const std::vector<Eigen::Vector2d> cells =
      LethalCellsNear(*map, in.map_T_base.translation(), reach + circumscribed + threshold + res);

  // Where each cell is from the chair now, and the clearance.
  const Pose2 base_T_map = in.map_T_base.inverse();
  std::vector<double> start_distance(cells.size());
  double clearance = kInfinity;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    start_distance[i] = SignedDistance(fp, base_T_map * cells[i]);
    clearance = std::min(clearance, start_distance[i]);
  }
  if (clearance < options.near_obstacle_distance) {
    cap(std::min(CapFactor(options.near_obstacle_speed, in.command.linear),
                 CapFactor(options.near_obstacle_turn_rate, in.command.angular)),
        SafetyReason::kLimitedNearObstacle);
    cmd = Twist{in.command.linear * scale, in.command.angular * scale};
    duration = sweep_time(cmd, &distance);
  }

  // The sweep: each cell must stay at least `floor` from the rectangle, or for a cell already
  // inside it, no deeper than it is (see the header).
  const double floor = std::clamp(clearance, 0.0, threshold);
  const double step = res / 2;  // no footprint point moves more than this between checks
  const double travel =
      std::max(std::abs(cmd.linear) * duration, circumscribed * std::abs(cmd.angular) * duration);
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / step)));
  const double near2 = std::pow(circumscribed + threshold, 2);
  bool hit = false;
  for (int k = 1; k <= steps && !hit; ++k) {
    const Pose2 pose = in.map_T_base * IntegrateTwist(cmd, duration * k / steps);
    const Pose2 inverse = pose.inverse();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if ((cells[i] - pose.translation()).squaredNorm() > near2) continue;
      const double d = SignedDistance(fp, inverse * cells[i]);
      const double required = start_distance[i] < 0 ? start_distance[i] : floor;
      if (d < required - kSlack) {
        hit = true;
        break;
      }
    }
  }

  SafetyVerdict verdict;
  verdict.stopping_distance_m = distance;
  verdict.clearance_m = clearance;
  if (hit) {
    verdict.reason = SafetyReason::kObstacleAhead;
    verdict.message = cmd.linear > 0   ? "Stopped: obstacle ahead."
                      : cmd.linear < 0 ? "Stopped: obstacle behind."
                                       : "Stopped: no room to turn here.";
    return verdict;
  }
  verdict.command = cmd;
  verdict.reason = limited;
  switch (limited) {
    case SafetyReason::kLimitedSlowZone:
      verdict.message = "Slow zone: driving slowly.";
      break;
    case SafetyReason::kLimitedNearObstacle:
      verdict.message = "Driving slowly near an obstacle.";
      break;
    case SafetyReason::kLimitedMaxSpeed:
      verdict.message = "Speed limited to the chair's maximum.";
      break;
    default:
      break;
  }
  return verdict;
}

}  // namespace autochair::nav::executive
