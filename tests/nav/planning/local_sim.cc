#include "tests/nav/planning/local_sim.h"

#include <algorithm>
#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::planning::testing {
std::vector<Pose2> PolylinePath(const std::vector<Eigen::Vector2d>& corners, double goal_yaw) {
  std::vector<Pose2> path;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const Eigen::Vector2d a = corners[i], b = corners[i + 1];
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * k / n;
      path.emplace_back(p.x(), p.y(), yaw);
    }
  }
  path.emplace_back(corners.back().x(), corners.back().y(), goal_yaw);
  return path;
}

void Box(costmap::Costmap& map, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const Eigen::Vector2d c = map.CellCenter({x, y});
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y()) {
        map.at({x, y}) = costmap::kLethalCost;
      }
    }
  }
}

ClosedLoopResult RunClosedLoop(LocalController& controller, ChairSim& chair,
                               const costmap::Costmap& map, const costmap::Footprint& footprint,
                               int max_steps, int hold_steps) {
  const LocalControllerOptions& o = controller.options();
  const double dt = o.control_period_s;
  ClosedLoopResult r;
  std::optional<Twist> previous;
  int hold = -1;  // steps left after arrival
  LocalPath truth(controller.path().poses());
  for (int step = 0; step < max_steps + hold_steps && hold != 0; ++step) {
    ControlInput in;
    in.now = TimeFromSeconds(chair.time);
    in.map_T_base = chair.pose;
    in.velocity = chair.velocity;
    in.local_costmap = &map;
    const ControlOutput out = controller.Step(in);
    r.last_status = out.status;
    if (out.status == ControlStatus::kBlocked) ++r.blocked_steps;
    if (hold > 0) {
      --hold;
      if (!out.command.IsZero() || out.status != ControlStatus::kArrived) {
        r.moved_after_arrival = true;
      }
    } else if (out.status == ControlStatus::kArrived) {
      r.arrived = true;
      r.steps = step;
      hold = hold_steps;
      if (hold == 0) break;
    } else if (step >= max_steps) {
      r.steps = step;
      break;
    }
    if (previous && !(out.status == ControlStatus::kBlocked && out.command.IsZero())) {
      const double dv = std::abs(out.command.linear) - std::abs(previous->linear);
      const double limit_v = (dv > 0 ? o.max_accel : o.max_decel) * dt + 1e-9;
      if (std::abs(out.command.linear - previous->linear) > limit_v ||
          std::abs(out.command.angular - previous->angular) > o.max_angular_accel * dt + 1e-9) {
        r.accel_violation = true;
      }
    }
    previous = out.command;
    chair.Command(out.command);
    chair.Advance(dt, [&](const Pose2& pose) {
      if (costmap::FootprintInCollision(map, pose, footprint)) r.contact = true;
    });
    const PathPoint near = truth.Nearest(chair.pose.translation(), 0, truth.length());
    r.max_cross_track = std::max(r.max_cross_track, near.distance);
  }
  if (!r.arrived) r.steps = max_steps;
  const Pose2& goal = truth.goal();
  r.final_distance = (chair.pose.translation() - goal.translation()).norm();
  r.final_yaw_error = std::abs(NormalizeAngle(chair.pose.yaw() - goal.yaw()));
  return r;
}

}  // namespace autochair::nav::planning::testing
