#include "nav/planning/route_planner.h"

#include <cmath>

#include "nav/core/angle.h"
#include "nav/planning/path_smoothing.h"

namespace autochair::nav::planning {
namespace {

// Steps by which a straight run is shortened until it fits, m.
constexpr double kRunStep = 0.1;
// The chair counts as already on a passage's approach within these of its line.
constexpr double kOnLineLateral = 0.2;  // m
constexpr double kOnLineHeading = 0.6;  // rad
// A goal this close to the exit line (beyond the opening) is driven to straight, m.
constexpr double kGoalNearExit = 0.3;
// A route arriving within this of the axis needs no turn into it, rad.
constexpr double kSquareAngle = 0.5;
// Headings checked when turning on the spot, rad apart.
constexpr double kTurnCheckStep = 0.1;
// Radii of the arcs tried into a straight run, m (largest first: the gentlest turn).
constexpr double kArcRadii[] = {0.9, 0.7, 0.5};

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The direction a path arrives at its pose `k` from, over the last kIncomingM before it.
constexpr double kIncomingM = 1.2;
Eigen::Vector2d Incoming(const std::vector<Pose2>& path, std::size_t k) {
  double length = 0;
  std::size_t i = k;
  while (i > 0 && length < kIncomingM) {
    length += (path[i].translation() - path[i - 1].translation()).norm();
    --i;
  }
  const Eigen::Vector2d d = path[k].translation() - path[i].translation();
  return d.norm() > 1e-6 ? d.normalized()
                         : Eigen::Vector2d(std::cos(path[k].yaw()), std::sin(path[k].yaw()));
}

void Append(std::vector<Pose2>& out, const std::vector<Pose2>& piece) {
  // Pieces meet at a shared pose: keep one.
  const std::size_t skip = out.empty() ? 0 : 1;
  out.insert(out.end(), piece.begin() + static_cast<std::ptrdiff_t>(std::min(skip, piece.size())),
             piece.end());
}

}  // namespace

RoutePlanner::RoutePlanner(const GlobalPlannerOptions& planner, const LaneOptions& lane,
                           const PassageOptions& passage, const costmap::Footprint& footprint,
                           const costmap::InflationProfile& profile)
    : planner_(planner, footprint, profile),
      model_(planner, footprint, profile),
      lane_(lane),
      passage_(passage),
      footprint_(footprint),
      profile_(profile),
      spacing_(planner.path_spacing) {}

std::vector<Pose2> RoutePlanner::Lane(const std::vector<Pose2>& poses,
                                      const costmap::Costmap& map) const {
  return KeepToSide(poses, map, footprint_, profile_, lane_);
}

std::vector<Pose2> RoutePlanner::StraightRuns(const NarrowPassage& passage, const Pose2& from,
                                              const Pose2& goal, const Eigen::Vector2d& incoming,
                                              bool* pre_plan) const {
  const Eigen::Vector2d& c = passage.centre;
  const Eigen::Vector2d& a = passage.axis;
  const double yaw = std::atan2(a.y(), a.x());
  auto free_run = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return model_.PoseFree(Pose2(q.x(), q.y(), yaw)) && model_.SegmentCost(p, q, true);
  };
  // Exit: the goal itself when it lies just beyond the opening, otherwise exit_m on (shorter
  // where a wall is nearer), square to the opening.
  const Eigen::Vector2d g = goal.translation() - c;
  std::optional<Pose2> exit;
  if (g.dot(a) > 0 && g.dot(a) < passage_.exit_m + kGoalNearExit &&
      std::abs(Cross(a, g)) < kOnLineLateral && model_.SegmentCost(c, goal.translation(), true)) {
    exit = goal;
  }
  for (double run = passage_.exit_m; !exit && run >= passage_.min_run_m - 1e-9; run -= kRunStep) {
    const Eigen::Vector2d q = c + run * a;
    if (free_run(c, q)) exit = Pose2(q.x(), q.y(), yaw);
  }
  if (!exit) return {};

  // Approach: from the chair when it is already on the line, otherwise approach_m before the
  // opening (less where a wall is nearer), reached by a turn on the spot where the chair can
  // turn there, else by an arc into the line.
  const Eigen::Vector2d f = from.translation() - c;
  const bool on_line = f.dot(a) > -passage_.approach_m - 0.05 &&
                       std::abs(Cross(a, f)) < kOnLineLateral &&
                       std::abs(NormalizeAngle(from.yaw() - yaw)) < kOnLineHeading;
  Polyline line;
  double start_yaw = yaw;
  if (on_line) {
    *pre_plan = false;
    start_yaw = from.yaw();
    line.push_back(from.translation());
    // Past the centre already: straight on to the exit.
    if (f.dot(a) < 0) line.push_back(c);
  } else {
    *pre_plan = true;
    line = Approach(passage, incoming, &start_yaw);
    if (line.empty()) return {};
    line.push_back(c);
  }
  line.push_back(exit->translation());
  std::vector<Pose2> poses = PosesAlongSegments(line, spacing_, start_yaw, exit->yaw());
  if (!poses.empty() && !on_line) {
    poses.front() = Pose2(line.front().x(), line.front().y(), start_yaw);
  }
  return poses;
}

Polyline RoutePlanner::Approach(const NarrowPassage& passage, const Eigen::Vector2d& incoming,
                                double* start_yaw) const {
  const Eigen::Vector2d& c = passage.centre;
  const Eigen::Vector2d& a = passage.axis;
  const double yaw = std::atan2(a.y(), a.x());
  const Eigen::Vector2d perp(-a.y(), a.x());
  // The way the chair comes along before turning into the opening (along the corridor).
  const double side = incoming.dot(perp) >= 0 ? 1.0 : -1.0;
  const bool square_already = incoming.dot(a) > std::cos(kSquareAngle);
  auto yaw_of = [](const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); };
  // True when the chair can turn on the spot at p from heading `from_yaw` to the axis.
  auto can_turn = [&](const Eigen::Vector2d& p, double from_yaw) {
    const double turn = NormalizeAngle(yaw - from_yaw);
    const int steps = static_cast<int>(std::ceil(std::abs(turn) / kTurnCheckStep));
    for (int k = 0; k <= steps; ++k) {
      if (!model_.PoseFree(Pose2(p.x(), p.y(), from_yaw + turn * k / std::max(1, steps)))) {
        return false;
      }
    }
    return true;
  };
  // A quarter circle of radius r ending at p square to the opening, entered heading e.
  auto arc = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& e, double r) {
    const Eigen::Vector2d o = p - r * e;
    const int n = std::max(2, static_cast<int>(std::ceil(r * M_PI / 2 / spacing_)));
    Polyline points;
    for (int k = 0; k <= n; ++k) {
      const double phi = M_PI / 2 * k / n;
      const Eigen::Vector2d q = o + r * (-std::cos(phi) * a + std::sin(phi) * e);
      const Eigen::Vector2d tangent = std::sin(phi) * a + std::cos(phi) * e;
      if (!model_.PoseFree(Pose2(q.x(), q.y(), yaw_of(tangent)))) return Polyline{};
      points.push_back(q);
    }
    return points;
  };
  std::optional<Eigen::Vector2d> fallback;
  for (double run = passage_.approach_m; run >= passage_.min_run_m - 1e-9; run -= kRunStep) {
    const Eigen::Vector2d p = c - run * a;
    if (!model_.PoseFree(Pose2(p.x(), p.y(), yaw)) || !model_.SegmentCost(c, p, true)) continue;
    if (!fallback) fallback = p;
    const Eigen::Vector2d e = side * perp;
    if (square_already || can_turn(p, yaw_of(e))) {
      *start_yaw = yaw;
      return {p};
    }
    for (const double r : kArcRadii) {
      for (const double s : {side, -side}) {
        Polyline points = arc(p, s * perp, r);
        if (points.empty()) continue;
        *start_yaw = yaw_of(s * perp);
        return points;
      }
    }
  }
  if (!fallback) return {};
  *start_yaw = yaw;  // no room to turn or swing in: the controller finds its way
  return {*fallback};
}

PlanResult RoutePlanner::Plan(const costmap::Costmap& map, const Pose2& start, const Pose2& goal) {
  PlanResult result = planner_.Plan(map, start, goal);
  if (!result.ok()) return result;
  passages_.clear();
  if (!passage_.align || passage_.max_passages == 0) {
    result.path.poses = Lane(result.path.poses, map);
    return result;
  }
  model_.Reset(map);

  std::vector<Pose2> route;
  std::vector<Pose2> ahead = result.path.poses;  // the search path from `from` to the goal
  Pose2 from = start;
  std::size_t scan = 0;  // where in `ahead` to look for the next passage
  while (static_cast<int>(passages_.size()) < passage_.max_passages) {
    const auto passage = FindNarrowPassage(ahead, scan, map, profile_, passage_);
    if (!passage) break;
    // Behind the chair already, or with the goal before it: not this one.
    const Eigen::Vector2d f = from.translation() - passage->centre;
    const Eigen::Vector2d g = goal.translation() - passage->centre;
    bool pre_plan = true;
    std::vector<Pose2> runs;
    if (f.dot(passage->axis) < passage_.exit_m - 0.05 && g.dot(passage->axis) > 0.2) {
      runs = StraightRuns(*passage, from, goal, Incoming(ahead, passage->pose), &pre_plan);
    }
    if (runs.empty()) {
      scan = passage->run_end;
      continue;
    }
    if (pre_plan) {
      PlanResult to_run = planner_.Plan(map, from, runs.front());
      result.stats.expansions += to_run.stats.expansions;
      if (!to_run.ok()) {  // the approach is unreachable from here: drive as first planned
        scan = passage->run_end;
        continue;
      }
      Append(route, Lane(to_run.path.poses, map));
    }
    Append(route, runs);
    passages_.push_back(*passage);
    from = runs.back();
    scan = 0;
    if (IsNear(from, goal, 1e-6, 1e-6)) {
      ahead.clear();
      break;
    }
    PlanResult rest = planner_.Plan(map, from, goal);
    result.stats.expansions += rest.stats.expansions;
    if (!rest.ok()) {  // should not happen (the whole route was found): keep the first plan
      passages_.clear();
      result.path.poses = Lane(result.path.poses, map);
      return result;
    }
    ahead = std::move(rest.path.poses);
  }
  if (!ahead.empty()) Append(route, Lane(ahead, map));
  result.path.poses = std::move(route);
  result.path.length = PolylineLength(result.path.poses);
  return result;
}

}  // namespace autochair::nav::planning
