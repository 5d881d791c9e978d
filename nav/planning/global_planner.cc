#include "nav/planning/global_planner.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "nav/planning/path_smoothing.h"

namespace autochair::nav::planning {
namespace {

// Smoothing rounds: after each, the smoother's points near a colliding pose are pinned to the
// shortcut path and the smoother runs again.
constexpr int kSmoothingRounds = 3;
// Points pinned on each side of one near a colliding pose.
constexpr int kPinRadius = 2;

std::string Where(const Pose2& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

// Heading offsets tried for a pose that collides at the path's tangent: the same ±22.5° the
// search allows a cell's heading to differ from its move's.
constexpr double kHeadingRepairs[] = {0.19634954084936207, -0.19634954084936207,
                                      0.39269908169872414, -0.39269908169872414};

// Checks every pose but the ends (checked before the search); a colliding pose that fits within
// ±22.5° of its heading is turned to fit. Returns false, listing the rest in `bad`, otherwise.
bool MakePosesFree(std::vector<Pose2>& poses, const CostModel& model,
                   std::vector<std::size_t>* bad = nullptr) {
  bool ok = true;
  for (std::size_t i = 1; i + 1 < poses.size(); ++i) {
    if (model.PoseFree(poses[i])) continue;
    bool repaired = false;
    for (double d : kHeadingRepairs) {
      const Pose2 turned(poses[i].x(), poses[i].y(), poses[i].yaw() + d);
      if (model.PoseFree(turned)) {
        poses[i] = turned;
        repaired = true;
        break;
      }
    }
    if (repaired) continue;
    ok = false;
    if (!bad) return false;
    bad->push_back(i);
  }
  return ok;
}

}  // namespace

GlobalPlanner::GlobalPlanner(const GlobalPlannerOptions& options,
                             const costmap::Footprint& footprint,
                             const costmap::InflationProfile& profile)
    : options_(options), model_(options, footprint, profile) {}

PlanResult GlobalPlanner::Plan(const costmap::Costmap& map, const Pose2& start, const Pose2& goal) {
  PlanResult result;
  auto fail = [&](const char* code, const std::string& message) {
    result.status = Status::Error(code, message);
    return result;
  };
  const auto start_cell = map.WorldToCell(start.translation());
  if (!start_cell) return fail(kStartOutsideMap, "start " + Where(start) + " is outside the map");
  const auto goal_cell = map.WorldToCell(goal.translation());
  if (!goal_cell) return fail(kGoalOutsideMap, "goal " + Where(goal) + " is outside the map");
  model_.Reset(map);
  if (!model_.PoseFree(start)) {
    return fail(kStartOccupied, "the chair collides at the start " + Where(start) + " (cost " +
                                    std::to_string(map.at(*start_cell)) + ")");
  }
  if (!model_.PoseFree(goal)) {
    return fail(kGoalOccupied, "the chair would collide at the goal " + Where(goal) + " (cost " +
                                   std::to_string(map.at(*goal_cell)) + ")");
  }

  GridSearch::Result found =
      search_.Search(model_, static_cast<std::uint32_t>(map.Index(*start_cell)),
                     static_cast<std::uint32_t>(map.Index(*goal_cell)), options_);
  result.stats.expansions = found.expansions;
  result.stats.coarse_expansions = found.coarse_expansions;
  result.stats.flood_expansions = found.flood_expansions;
  if (found.outcome == SearchOutcome::kTimeout) {
    return fail(kTimeout, "no path within the search budget after " +
                              std::to_string(found.expansions) + " expansions");
  }
  if (found.outcome == SearchOutcome::kNoPath) {
    return fail(kNoPath, "no traversable path from " + Where(start) + " to " + Where(goal));
  }
  result.stats.search_cost = found.cost.back();

  // The search's path through cell centres, from the exact start to the exact goal.
  const std::size_t n = found.cells.size();
  Polyline points;
  std::vector<double> cost;
  std::vector<Pose2> raw;
  points.push_back(start.translation());
  cost.push_back(0.0);
  raw.push_back(start);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Eigen::Vector2d c = map.CellCenter(map.IndexToCell(found.cells[k]));
    points.push_back(c);
    cost.push_back(found.cost[k]);
    raw.emplace_back(c.x(), c.y(),
                     found.headings[k] * 2 * std::numbers::pi / CostModel::kHeadingClasses);
  }
  points.push_back(goal.translation());
  cost.push_back(std::max(found.cost.back(), cost.back()));
  raw.push_back(goal);
  result.stats.search_length = PolylineLength(raw);

  auto finish = [&](std::vector<Pose2> poses, int level) {
    result.path.poses = std::move(poses);
    result.path.length = PolylineLength(result.path.poses);
    result.stats.smoothing_level = level;
    return result;
  };
  if (!options_.smooth || points.size() <= 2) return finish(std::move(raw), 0);

  const Polyline shortcut = ShortcutPath(points, cost, model_, options_.shortcut_cost_tolerance);
  const Polyline dense = Resample(shortcut, options_.smoothing_spacing);
  std::vector<bool> pinned(dense.size(), false);
  for (int round = 0; round < kSmoothingRounds; ++round) {
    const Polyline smoothed =
        SmoothPolyline(dense, options_.smoothing_iterations, options_.smooth_weight,
                       options_.data_weight, pinned, &model_);
    std::vector<Pose2> poses =
        PosesAlong(Resample(smoothed, options_.path_spacing), start.yaw(), goal.yaw());
    std::vector<std::size_t> bad;
    if (MakePosesFree(poses, model_, &bad)) return finish(std::move(poses), 2);
    // Pin the smoother's points nearest each colliding pose (and their neighbours) to the
    // shortcut path, which the segment checks passed.
    for (std::size_t b : bad) {
      std::size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < smoothed.size(); ++k) {
        const double d = (smoothed[k] - poses[b].translation()).squaredNorm();
        if (d < best) best = d, nearest = k;
      }
      const std::size_t lo = nearest >= kPinRadius ? nearest - kPinRadius : 0;
      for (std::size_t k = lo; k <= nearest + kPinRadius && k < pinned.size(); ++k) {
        pinned[k] = true;
      }
    }
  }
  std::vector<Pose2> poses =
      PosesAlongSegments(shortcut, options_.path_spacing, start.yaw(), goal.yaw());
  if (MakePosesFree(poses, model_)) return finish(std::move(poses), 1);
  return finish(std::move(raw), 0);
}

}  // namespace autochair::nav::planning
