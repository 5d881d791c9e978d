#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/core/twist.h"
#include "nav/core/twist_motion.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/planning/local_controller.h"

namespace autochair::nav::planning::testing {

// A differential-drive chair for closed-loop tests: commands act after a fixed latency, the
// wheels follow them within acceleration limits, the pose integrates exactly.
struct ChairSim {
  Pose2 pose;
  Twist velocity;
  double time = 0;                               // s
  double latency = 0.25;                         // s
  double linear_accel = 0.8;                     // m/s^2 (ChairModel::max_accel)
  double angular_accel = 2.5;                    // rad/s^2
  std::deque<std::pair<double, Twist>> pending;  // (time it acts, command)
  Twist acting;                                  // the command the drive follows now

  void Command(const Twist& twist) { pending.emplace_back(time + latency, twist); }
  // Advances by dt in 10 ms steps; calls `check(pose)` after each.
  template <class F>
  void Advance(double dt, F&& check) {
    constexpr double kStep = 0.01;
    auto toward = [](double value, double target, double step) {
      return std::clamp(target, value - step, value + step);
    };
    for (int i = 0; i < static_cast<int>(std::lround(dt / kStep)); ++i) {
      while (!pending.empty() && pending.front().first <= time + 1e-9) {
        acting = pending.front().second;
        pending.pop_front();
      }
      const Twist before = velocity;
      velocity.linear = toward(velocity.linear, acting.linear, linear_accel * kStep);
      velocity.angular = toward(velocity.angular, acting.angular, angular_accel * kStep);
      const Twist mean{(before.linear + velocity.linear) / 2,
                       (before.angular + velocity.angular) / 2};
      pose = pose * IntegrateTwist(mean, kStep);
      time += kStep;
      check(pose);
    }
  }
};

// A path through the corners, sampled every 5 cm, each pose facing along its segment; the last
// pose has `goal_yaw`.
std::vector<Pose2> PolylinePath(const std::vector<Eigen::Vector2d>& corners, double goal_yaw);

// Marks the cells of the axis-aligned box [lo, hi] lethal.
void Box(costmap::Costmap& map, Eigen::Vector2d lo, Eigen::Vector2d hi);

struct ClosedLoopResult {
  bool arrived = false;
  bool contact = false;              // the chair's rectangle touched a lethal cell
  int steps = 0;                     // until arrival or the end
  double max_cross_track = 0;        // true pose from the path, m
  double final_distance = 0;         // from the goal, m
  double final_yaw_error = 0;        // rad
  bool moved_after_arrival = false;  // a non-zero command or another status after arriving
  bool accel_violation = false;      // consecutive commands beyond the controller's limits
  ControlStatus last_status = ControlStatus::kNoPath;
  int blocked_steps = 0;
};

// Runs controller and chair for at most max_steps control periods, then `hold_steps` more
// after arrival; checks the footprint against the map every 10 ms.
ClosedLoopResult RunClosedLoop(LocalController& controller, ChairSim& chair,
                               const costmap::Costmap& map, const costmap::Footprint& footprint,
                               int max_steps, int hold_steps = 30);

}  // namespace autochair::nav::planning::testing
