#include "nav/planning/narrow_passage.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autochair::nav::planning {
namespace {

// Re-centring rounds: the opening is measured again from its last centre, square to its last
// axis, so the sides' nearest cells end up abreast (mid-jamb) rather than at a frame's corner.
constexpr int kCentringRounds = 3;

costmap::Cost CostAt(const costmap::Costmap& map, const Eigen::Vector2d& p) {
  const auto cell = map.WorldToCell(p);
  return cell ? map.at(*cell) : costmap::kNoInformation;
}

// The travel direction at pose k, from its neighbours' positions (its yaw when they coincide).
Eigen::Vector2d DirectionAt(const std::vector<Pose2>& path, std::size_t k) {
  constexpr std::size_t kSpan = 3;
  const std::size_t lo = k >= kSpan ? k - kSpan : 0;
  const std::size_t hi = std::min(path.size() - 1, k + kSpan);
  const Eigen::Vector2d d = path[hi].translation() - path[lo].translation();
  if (d.norm() > 1e-6) return d.normalized();
  return {std::cos(path[k].yaw()), std::sin(path[k].yaw())};
}

struct Sides {
  Eigen::Vector2d left, right;
};

// The nearest lethal cell centre on each side of the line through p along d, within radius.
std::optional<Sides> NearestSides(const costmap::Costmap& map, const Eigen::Vector2d& p,
                                  const Eigen::Vector2d& d, double radius) {
  const double res = map.resolution();
  const int reach = static_cast<int>(std::ceil(radius / res));
  const CellIndex c = map.WorldToCellUnchecked(p);
  double best_left = radius * radius, best_right = radius * radius;
  std::optional<Eigen::Vector2d> left, right;
  for (int y = c.y - reach; y <= c.y + reach; ++y) {
    for (int x = c.x - reach; x <= c.x + reach; ++x) {
      const CellIndex q{x, y};
      if (!map.Contains(q) || map.at(q) != costmap::kLethalCost) continue;
      const Eigen::Vector2d v = map.CellCenter(q) - p;
      const double d2 = v.squaredNorm();
      const double side = d.x() * v.y() - d.y() * v.x();
      if (side > 0 && d2 < best_left) best_left = d2, left = v + p;
      if (side < 0 && d2 < best_right) best_right = d2, right = v + p;
    }
  }
  if (!left || !right) return std::nullopt;
  return Sides{*left, *right};
}

// The opening around path pose k, or nullopt when there is no obstacle on one side or the
// sides are too far apart.
std::optional<NarrowPassage> OpeningAt(const std::vector<Pose2>& path, std::size_t k,
                                       const costmap::Costmap& map, const PassageOptions& options) {
  const Eigen::Vector2d travel = DirectionAt(path, k);
  Eigen::Vector2d p = path[k].translation(), d = travel;
  NarrowPassage out;
  for (int round = 0; round < kCentringRounds; ++round) {
    const auto sides = NearestSides(map, p, d, options.search_radius_m);
    if (!sides) return std::nullopt;
    const Eigen::Vector2d across = sides->left - sides->right;
    if (across.norm() < 1e-9) return std::nullopt;
    out.left = sides->left;
    out.right = sides->right;
    out.width_m = across.norm() - map.resolution();  // between the cells' facing edges
    out.centre = 0.5 * (sides->left + sides->right);
    out.axis = Eigen::Vector2d(across.y(), -across.x()).normalized();
    if (out.axis.dot(travel) < 0) out.axis = -out.axis;
    p = out.centre;
    d = out.axis;
  }
  if (out.width_m > options.max_width_m) return std::nullopt;
  return out;
}

}  // namespace

std::optional<NarrowPassage> FindNarrowPassage(const std::vector<Pose2>& path, std::size_t from,
                                               const costmap::Costmap& map,
                                               const costmap::InflationProfile& profile,
                                               const PassageOptions& options) {
  const costmap::Cost narrow =
      std::max<costmap::Cost>(1, profile.CostAtDistance(options.max_clearance_m));
  auto is_narrow = [&](std::size_t i) {
    const costmap::Cost c = CostAt(map, path[i].translation());
    return c >= narrow && c != costmap::kNoInformation;
  };
  std::size_t i = from;
  while (i < path.size()) {
    while (i < path.size() && !is_narrow(i)) ++i;
    if (i >= path.size()) break;
    // The stretch's costliest poses: the middle one is nearest the opening's narrowest line.
    costmap::Cost worst = 0;
    const std::size_t begin = i;
    std::size_t first = i, last = i;
    for (; i < path.size() && is_narrow(i); ++i) {
      const costmap::Cost c = CostAt(map, path[i].translation());
      if (c > worst) worst = c, first = last = i;
      if (c == worst) last = i;
    }
    auto passage = OpeningAt(path, (first + last) / 2, map, options);
    if (!passage) continue;
    // The pose nearest the measured centre, within the stretch.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = begin; k < i; ++k) {
      const double d = (path[k].translation() - passage->centre).squaredNorm();
      if (d < best) best = d, passage->pose = k;
    }
    passage->run_end = i;
    return passage;
  }
  return std::nullopt;
}

}  // namespace autochair::nav::planning
