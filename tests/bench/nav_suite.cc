// Suite `nav`: the whole stack in lockstep simulation on the world's ground-truth map, driving
// to random reachable goals while the world's people walk. Success is judged by the
// simulator's truth, not by what the stack believes.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "hw/sim/world_map.h"
#include "nav/core/clock.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "server/runtime/lockstep_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stack.h"
#include "tests/bench/bench_suite.h"
#include "tests/nav/planning/reference_dijkstra.h"

namespace autochair::bench {
namespace {

using nav::executive::MissionState;

constexpr double kArrivedTolerance = 0.3;  // truth within this of the goal counts, m
constexpr double kMinGoalDistance = 3.0;   // goals at least this far apart (straight line), m
constexpr double kPersonNear = 2.5;        // a stop with a person this close is for them, m
constexpr double kGoalClearance = 0.25;    // goals keep this far from anything, m

struct GoalSampler {
  nav::costmap::Costmap inflated;
  nav::costmap::DistanceField field;
  nav::costmap::Footprint footprint;
  nav::planning::testing::ReferenceDijkstra dijkstra;
};

// A random pose whose footprint stays kGoalClearance from obstacles, reachable from `from`, at
// least kMinGoalDistance away; its shortest-path length (m) in *length.
std::optional<nav::Pose2> SampleGoal(GoalSampler& s, const nav::Pose2& from, std::mt19937_64& rng,
                                     double* length) {
  const auto& map = s.inflated;
  std::uniform_int_distribution<int> ux(0, map.width() - 1), uy(0, map.height() - 1);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  const auto from_cell = map.WorldToCell(from.translation());
  if (!from_cell) return std::nullopt;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const nav::CellIndex c{ux(rng), uy(rng)};
    if (map.at(c) >= nav::costmap::kInscribedCost) continue;
    const nav::Pose2 goal(map.CellCenter(c).x(), map.CellCenter(c).y(), yaw(rng));
    if ((goal.translation() - from.translation()).norm() < kMinGoalDistance) continue;
    if (nav::costmap::FootprintClearance(s.field, goal, s.footprint) < kGoalClearance) continue;
    const auto path = s.dijkstra.Search(map, *from_cell, c);
    if (!path.found) continue;
    *length = path.length;
    return goal;
  }
  return std::nullopt;
}

nav::Result<BenchReport> RunNavSuite(const BenchContext& ctx) {
  auto goals_opt = ctx.GetNumber("goals", 20, 1, 10000);
  if (!goals_opt.ok()) return goals_opt.status();
  const int goal_count = static_cast<int>(*goals_opt);
  const bool trace = ctx.Get("trace", "no") == "yes";
  server::Config config = ctx.config;
  config.sim.world = ctx.Get("world", config.sim.world);
  config.sim.seed = static_cast<int>(ctx.seed);

  nav::ManualClock clock;
  server::Runtime runtime(config.runtime, clock);
  auto devices = server::BuildStack(config, runtime, clock.Now());
  if (!devices.ok()) return devices.status();
  const hw::sim::Simulator& sim = *(*devices)->simulator;
  server::LockstepRunner runner(runtime, clock);

  // The same map the stack plans on, inflated the same way, to draw goals and measure the
  // shortest path.
  GoalSampler sampler;
  sampler.footprint = nav::costmap::Footprint::FromChair(config.chair);
  sampler.inflated =
      nav::costmap::CostmapFromGrid(hw::sim::WorldOccupancyGrid(sim.world(), config.chair));
  sampler.field = nav::costmap::ComputeDistanceField(sampler.inflated);
  nav::costmap::Inflate(sampler.inflated, sampler.footprint, config.nav.costmap.inflation,
                        sampler.inflated);
  std::mt19937_64 rng(ctx.seed);

  // Let the camera, perception and localization start up.
  runner.RunFor(nav::FromSeconds(1.0));

  const double speed = config.nav.controller.max_speed;
  std::vector<double> control_ms, plan_ms, time_ratios;
  int successes = 0, attempted = 0, stops_for_people = 0;
  const int contacts_before = static_cast<int>(sim.contacts().size());
  int traced_contacts = contacts_before;
  nlohmann::json cases = nlohmann::json::array();
  for (int g = 0; g < goal_count; ++g) {
    double shortest = 0;
    const auto goal = SampleGoal(sampler, sim.true_pose(), rng, &shortest);
    if (!goal) break;
    ++attempted;
    server::GoalCommand command;
    command.goals.push_back({*goal, "goal " + std::to_string(g + 1)});
    command.source = "bench";
    runtime.Post(command);
    const nav::Time start = clock.Now();
    std::int64_t plans = runtime.state().nav.plans;
    const std::int64_t events_before = runtime.state().nav.events_total;
    bool moving = false;
    const auto done = [&](const server::RuntimeState& st) {
      const auto& n = st.nav;
      if (n.mission == MissionState::kDriving) control_ms.push_back(n.control_ms);
      if (n.plans != plans) {
        plans = n.plans;
        plan_ms.push_back(n.plan_ms);
      }
      // A stop on the way, with a person near: the chair stopped for them.
      const double v = std::abs(sim.true_speed());
      if (moving && v < 0.05 &&
          (sim.true_pose().translation() - goal->translation()).norm() > 1.0) {
        for (const auto& person : sim.PeopleAt(sim.elapsed_s())) {
          if ((person.center - sim.true_pose().translation()).norm() < kPersonNear) {
            ++stops_for_people;
            break;
          }
        }
      }
      moving = v > 0.2 ? true : (v < 0.05 ? false : moving);
      // Near people (or at a contact) the trace is every tick, with what the tracker follows.
      bool person_near = false;
      for (const auto& person :
           trace ? sim.PeopleAt(sim.elapsed_s()) : std::vector<hw::sim::SolidCylinder>{}) {
        person_near |= (person.center - sim.true_pose().translation()).norm() < kPersonNear;
      }
      if (trace && static_cast<int>(sim.contacts().size()) > traced_contacts) {
        for (; traced_contacts < static_cast<int>(sim.contacts().size()); ++traced_contacts) {
          const auto& c = sim.contacts()[traced_contacts];
          std::cerr << "CONTACT t=" << c.time_s << " at (" << c.point.x() << ", " << c.point.y()
                    << ") with " << c.what << "\n";
        }
      }
      if (trace && (person_near || st.tick % 10 == 0)) {
        std::cerr << "goal " << g + 1 << " t=" << nav::ToSeconds(st.now) << " truth "
                  << sim.true_pose() << " v=" << sim.true_speed() << " "
                  << nav::executive::ToString(n.mission) << " ctl=" << n.control_status
                  << " gate=" << n.gate_reason
                  << (n.events.empty()
                          ? ""
                          : " last event: " + n.events.back().code + " " + n.events.back().message);
        for (const auto& person : sim.PeopleAt(sim.elapsed_s())) {
          std::cerr << " person (" << person.center.x() << ", " << person.center.y() << ")";
        }
        for (const auto& m : n.moving_obstacles) {
          std::cerr << " track (" << m.position.x() << ", " << m.position.y() << ") v ("
                    << m.velocity.x() << ", " << m.velocity.y() << ")";
        }
        std::cerr << "\n";
      }
      // Done once the mission has said something and is no longer running.
      return n.events_total > events_before && !nav::executive::IsActive(n.mission);
    };
    const double timeout = 3.0 * shortest / speed + 60.0;
    runner.RunUntil(done, nav::FromSeconds(timeout));
    const double taken = nav::ToSeconds(clock.Now() - start);
    const auto& state = runtime.state();
    const double miss = (sim.true_pose().translation() - goal->translation()).norm();
    const bool arrived = state.nav.mission == MissionState::kArrived && miss <= kArrivedTolerance;
    if (arrived) {
      ++successes;
      time_ratios.push_back(taken / (shortest / speed));
    } else if (nav::executive::IsActive(state.nav.mission)) {
      runtime.Post(server::CancelCommand{"benchmark timeout", "bench"});
      runner.Step();
    }
    cases.push_back({{"goal", {goal->x(), goal->y(), goal->yaw()}},
                     {"shortest_m", shortest},
                     {"time_s", taken},
                     {"arrived", arrived},
                     {"miss_m", miss},
                     {"mission", std::string(nav::executive::ToString(state.nav.mission))},
                     {"reason", state.nav.failure.code()}});
    // A contact stops the simulated chair for good (its drive reports the fault), as a real
    // collision would need someone to come: the run ends there.
    if (static_cast<int>(sim.contacts().size()) > contacts_before) break;
  }
  BenchReport report;
  report.cases = cases;
  const int collisions = static_cast<int>(sim.contacts().size()) - contacts_before;
  double ratio_mean = 0;
  for (double r : time_ratios) ratio_mean += r / static_cast<double>(time_ratios.size());
  report.Add("success_rate", attempted > 0 ? static_cast<double>(successes) / attempted : 0.0);
  report.Add("collisions", collisions);
  report.Add("time_ratio_mean", ratio_mean);
  report.Add("control_ms_median", Median(control_ms));
  report.Add("plan_ms_median", Median(plan_ms));
  report.Add("stops_for_people", stops_for_people);
  report.Add("goals", attempted);
  report.Add("simulated_s", sim.elapsed_s());
  return report;
}

}  // namespace

SuiteInfo NavSuite() {
  return {"nav",
          "the whole stack in lockstep simulation: random reachable goals, people walking",
          {{"world", "bundled world name or world file (default: the config's, office)"},
           {"goals", "goals to drive to, one after another (default 20)"},
           {"trace",
            "yes: print the chair's state once a simulated second (every tick near people), "
            "the people, the tracks and each contact (default no)"}},
          RunNavSuite};
}

}  // namespace autochair::bench
