// Suite `plan`: the global planner on a real map. Loads a map_server map, inflates it for the
// configured chair, draws start/goal poses in free space (the chair's rectangle clear of
// lethal cells at a random heading, and the pose attached to the rectangle lattice below), and
// runs both our planner and a plain 8-connected Dijkstra (the reference; it ignores the cost
// gradient and avoids cells ≥ inscribed) on every pair.
//
// Feasible pairs: the reference finds a path AND the chair's rectangle can drive from start to
// goal (RectangleReachability: connected components of a (cell, 22.5° heading) lattice, turning
// in place and stepping along the heading, every state's rectangle clear of lethal cells). The
// reference alone is not a fair judge: its corridor only admits the inscribed circle (0.33 m),
// and on the real maps many doorways and gaps pass the circle but not the 1.07 × 0.66 m chair
// at any heading (seed 1, 200 pairs: 7 / 5 / 27 of the reference's feasible pairs on aces /
// freiburg-079 / intel are unreachable on the lattice; before this definition, every planner
// failure on the real maps was such a pair, and the planner solved every lattice-feasible one).
// `reference_feasible_pairs` keeps the reference's own count. Success, timing (ours and the
// reference's), length ratio and clearance are measured on the feasible pairs; `infeasible_max_ms`
// is our slowest answer on the others (how long it takes to say no), and
// `rectangle_infeasible_solved` counts pairs the lattice rejects that we still planned (our
// search checks the rectangle at each cell's heading but not the turns between).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "maps/map_server_io.h"
#include "nav/costmap/inflation.h"
#include "nav/planning/global_planner.h"
#include "tests/bench/bench_suite.h"
#include "tests/nav/planning/rectangle_reachability.h"
#include "tests/nav/planning/reference_dijkstra.h"

namespace autochair::bench {
namespace {

using nav::costmap::Costmap;

// Cells off the map are unknown, not lethal: they do not bound the clearance.
constexpr double kOffMap = std::numeric_limits<double>::infinity();

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// A uniformly random free pose: its cell below inscribed (and known), the rectangle clear of
// lethal cells at its heading, and a lattice state of its cell near that heading free too (so
// that the pose's reachability is defined).
nav::Result<nav::Pose2> RandomFreePose(const Costmap& map, const nav::costmap::Footprint& fp,
                                       const nav::planning::testing::RectangleReachability& reach,
                                       std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> cell(0, map.costs().size() - 1);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), jitter(-0.5, 0.5);
  for (int attempt = 0; attempt < 1000000; ++attempt) {
    const std::size_t i = cell(rng);
    if (map.costs()[i] >= nav::costmap::kInscribedCost) continue;
    const Eigen::Vector2d c = map.CellCenter(map.IndexToCell(i)) +
                              map.resolution() * Eigen::Vector2d(jitter(rng), jitter(rng)) * 0.99;
    const nav::Pose2 pose(c.x(), c.y(), yaw(rng));
    if (!nav::costmap::FootprintInCollision(map, pose, fp) && reach.OnLattice(pose)) return pose;
  }
  return nav::Status::Error("bad_map", "the map has no free space for the chair");
}

nlohmann::json PoseJson(const nav::Pose2& p) { return {p.x(), p.y(), p.yaw()}; }

nav::Result<BenchReport> RunPlanSuite(const BenchContext& ctx) {
  const std::string map_path = ctx.Get("map", "");
  if (map_path.empty()) return nav::Status::Error("bad_option", "--map M.yaml is required");
  auto pairs = ctx.GetNumber("pairs", 200, 1, 100000);
  if (!pairs.ok()) return pairs.status();
  auto grid = maps::LoadMapServerMap(map_path);
  if (!grid.ok()) return grid.status();

  const nav::costmap::Footprint footprint = nav::costmap::Footprint::FromChair(ctx.config.chair);
  const nav::costmap::InflationProfile profile({}, footprint, grid->resolution());
  Costmap map = nav::costmap::CostmapFromGrid(*grid);
  nav::costmap::Inflate(map, profile, map);
  const nav::costmap::DistanceField field = nav::costmap::ComputeDistanceField(map);

  nav::planning::GlobalPlanner planner({}, footprint, profile);
  nav::planning::testing::ReferenceDijkstra reference;
  const nav::planning::testing::RectangleReachability reach(map, footprint, profile);
  std::mt19937_64 rng(ctx.seed);

  std::vector<double> ours_ms, ref_ms, ratios;
  double min_clearance = std::numeric_limits<double>::infinity(), infeasible_max_ms = 0;
  int feasible = 0, reference_feasible = 0, solved = 0, smoothed = 0,
      rectangle_infeasible_solved = 0;
  BenchReport report;
  for (int k = 0; k < static_cast<int>(*pairs); ++k) {
    auto start = RandomFreePose(map, footprint, reach, rng);
    if (!start.ok()) return start.status();
    auto goal = RandomFreePose(map, footprint, reach, rng);
    if (!goal.ok()) return goal.status();
    if (k == 0) {  // warm-up: both allocate their per-cell buffers on the first search
      (void)planner.Plan(map, *start, *goal);
      (void)reference.Search(map, *map.WorldToCell(start->translation()),
                             *map.WorldToCell(goal->translation()));
    }
    auto t0 = std::chrono::steady_clock::now();
    const auto ref = reference.Search(map, *map.WorldToCell(start->translation()),
                                      *map.WorldToCell(goal->translation()));
    const double ref_time = MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const nav::planning::PlanResult ours = planner.Plan(map, *start, *goal);
    const double our_time = MsSince(t0);
    const bool rectangle = reach.Connected(*start, *goal);
    const bool is_feasible = ref.found && rectangle;

    nlohmann::json c = {{"start", PoseJson(*start)},
                        {"goal", PoseJson(*goal)},
                        {"feasible", is_feasible},
                        {"reference_feasible", ref.found},
                        {"rectangle_feasible", rectangle},
                        {"status", ours.ok() ? "ok" : ours.status.code()},
                        {"ms", our_time},
                        {"reference_ms", ref_time},
                        {"expansions", ours.stats.expansions},
                        {"flood_expansions", ours.stats.flood_expansions}};
    reference_feasible += ref.found;
    if (!is_feasible) {
      infeasible_max_ms = std::max(infeasible_max_ms, our_time);
      rectangle_infeasible_solved += ref.found && ours.ok();
    }
    if (is_feasible) {
      ++feasible;
      ours_ms.push_back(our_time);
      ref_ms.push_back(ref_time);
      c["reference_length"] = ref.length;
    }
    if (is_feasible && ours.ok()) {
      ++solved;
      smoothed += ours.stats.smoothing_level == 2;
      // A one-cell reference path is 0 long; such pairs say nothing about length.
      if (ref.length > 0) ratios.push_back(ours.path.length / ref.length);
      double clearance = std::numeric_limits<double>::infinity();
      for (const nav::Pose2& p : ours.path.poses) {
        // A lethal cell under the chair reads as a negative clearance (the field says 0).
        const double d = nav::costmap::FootprintInCollision(map, p, footprint)
                             ? -map.resolution()
                             : nav::costmap::FootprintClearance(field, p, footprint, kOffMap);
        clearance = std::min(clearance, d);
      }
      min_clearance = std::min(min_clearance, clearance);
      c["length"] = ours.path.length;
      c["clearance_m"] = clearance;
      c["smoothing_level"] = ours.stats.smoothing_level;
    }
    report.cases.push_back(std::move(c));
  }

  double ratio_sum = 0;
  for (double r : ratios) ratio_sum += r;
  const double median = Median(ours_ms), ref_median = Median(ref_ms);
  report.Add("pairs", *pairs);
  report.Add("feasible_pairs", feasible);
  report.Add("reference_feasible_pairs", reference_feasible);
  report.Add("success_rate", feasible ? static_cast<double>(solved) / feasible : 0.0);
  report.Add("median_ms", median);
  report.Add("p95_ms", Percentile(ours_ms, 95));
  report.Add("max_ms", ours_ms.empty() ? 0.0 : *std::max_element(ours_ms.begin(), ours_ms.end()));
  report.Add("reference_median_ms", ref_median);
  report.Add("speedup_vs_reference", ref_median / std::max(1e-9, median));
  report.Add("length_ratio_mean", ratios.empty() ? 0.0 : ratio_sum / ratios.size());
  report.Add("min_clearance_m", std::isfinite(min_clearance) ? min_clearance : 0.0);
  report.Add("smoothed_fraction", solved ? static_cast<double>(smoothed) / solved : 0.0);
  report.Add("infeasible_max_ms", infeasible_max_ms);
  report.Add("rectangle_infeasible_solved", rectangle_infeasible_solved);
  report.table = "map " + map_path + ": " + std::to_string(map.width()) + " x " +
                 std::to_string(map.height()) + " cells; timings over feasible pairs";
  return report;
}

}  // namespace

SuiteInfo PlanSuite() {
  return {"plan",
          "global planner on a map_server map: ours vs plain Dijkstra, success, time, length",
          {{"map", "map_server YAML file (required)"},
           {"pairs", "random start/goal pairs in free space (default 200)"}},
          RunPlanSuite};
}

}  // namespace autochair::bench
