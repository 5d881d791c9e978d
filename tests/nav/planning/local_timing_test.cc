// The local controller's step time on the paper's 4 m x 4 m, 5 cm local costmap, printed for the
// record and never asserted: tests check behaviour, a slow machine must not fail here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "nav/planning/local_controller.h"
#include "tests/nav/planning/local_sim.h"

namespace autochair::nav::planning {
namespace {

TEST(LocalControllerTimingTest, PrintsTheStepTime) {
  // A cluttered local window: corridor walls 1.4 m apart and a box ahead.
  costmap::Costmap map({-2.0, -2.0}, 0.05, 80, 80, costmap::kFreeCost);
  testing::Box(map, {-2.0, 0.7}, {2.0, 0.75});
  testing::Box(map, {-2.0, -0.75}, {2.0, -0.7});
  testing::Box(map, {1.5, -0.1}, {1.7, 0.3});
  const costmap::Footprint chair = costmap::Footprint::FromChair(ChairModel{});
  LocalController controller(LocalControllerOptions{}, chair);
  controller.SetPath(testing::PolylinePath({{-1.5, 0}, {6, 0}}, 0));
  std::vector<double> ms;
  Twist v{0.6, 0.0};
  for (int i = 0; i < 200; ++i) {
    ControlInput in;
    in.now = TimeFromSeconds(0.1 * i);
    in.map_T_base = Pose2(-1.5, 0, 0);  // standing still: every step sees the same clutter
    in.velocity = v;
    in.local_costmap = &map;
    const auto start = std::chrono::steady_clock::now();
    const ControlOutput out = controller.Step(in);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    if (i == 0) std::printf("rollouts %d, admissible %d\n", out.rollouts, out.admissible);
    controller.Reset();
    controller.SetPath(testing::PolylinePath({{-1.5, 0}, {6, 0}}, 0));
  }
  std::sort(ms.begin(), ms.end());
  std::printf("control_ms median %.3f, p90 %.3f, max %.3f\n", ms[ms.size() / 2],
              ms[ms.size() * 9 / 10], ms.back());
}

}  // namespace
}  // namespace autochair::nav::planning
