#include "tests/nav/slam/synthetic_scans.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace autochair::nav::slam::testing {

void SegmentWorld::AddBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Eigen::Vector2d a = lo, b(hi.x(), lo.y()), c = hi, d(lo.x(), hi.y());
  walls.push_back({a, b});
  walls.push_back({b, c});
  walls.push_back({c, d});
  walls.push_back({d, a});
}

SegmentWorld AnalyticRoom() {
  SegmentWorld w;
  // Outer walls with a 0.5 m deep niche in the top wall between x = 5 and 6.
  w.walls.push_back({{0, 0}, {8, 0}});
  w.walls.push_back({{8, 0}, {8, 6}});
  w.walls.push_back({{8, 6}, {6, 6}});
  w.walls.push_back({{6, 6}, {6, 6.5}});
  w.walls.push_back({{6, 6.5}, {5, 6.5}});
  w.walls.push_back({{5, 6.5}, {5, 6}});
  w.walls.push_back({{5, 6}, {0, 6}});
  w.walls.push_back({{0, 6}, {0, 0}});
  w.AddBox({2.0, 3.5}, {2.4, 3.9});           // a pillar
  w.AddBox({6.2, 0.0}, {8.0, 0.6});           // a cabinet against the bottom wall
  w.walls.push_back({{0, 2.0}, {1.2, 2.6}});  // a slanted shelf
  return w;
}

SegmentWorld SquareCorridor(double side, double width) {
  SegmentWorld w;
  w.AddBox({0, 0}, {side, side});
  w.AddBox({width, width}, {side - width, side - width});
  // Posts (0.2 m) on the outer walls and 0.3 m alcove-like boxes on the inner block, placed
  // irregularly so that no two stretches look alike.
  const double posts[] = {1.7, 3.1, 5.6, 6.4, 8.9, 10.2};
  for (int k = 0; k < 6; ++k) {
    const double t = posts[k] * side / 12.0;
    w.AddBox({t, 0.0}, {t + 0.2, 0.2});                        // bottom wall
    w.AddBox({side - 0.2, t}, {side, t + 0.2});                // right wall
    w.AddBox({side - t - 0.2, side - 0.2}, {side - t, side});  // top wall
    w.AddBox({0.0, side - t - 0.2}, {0.2, side - t});          // left wall
  }
  const double bumps[] = {3.8, 7.3};
  for (double b : bumps) {
    const double t = b * side / 12.0;
    w.AddBox({t, width - 0.0}, {t + 0.4, width + 0.3});
    w.AddBox({side - width - 0.3, t}, {side - width, t + 0.4});
    w.AddBox({side - t - 0.4, side - width - 0.3}, {side - t, side - width});
    w.AddBox({width, side - t - 0.4}, {width + 0.3, side - t});
  }
  return w;
}

namespace {

// Distance along the ray o + t d (|d| = 1) to the segment, or +inf.
double RayHit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-12) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
  const double u = (w.x() * d.y() - w.y() * d.x()) / denom;
  if (t <= 1e-9 || u < 0.0 || u > 1.0) return std::numeric_limits<double>::infinity();
  return t;
}

}  // namespace

RangeScan SimulateScan(const SegmentWorld& world, const Pose2& pose, int beams, double fov_rad,
                       double max_range, double range_sigma, NormalRng* rng) {
  RangeScan scan;
  scan.angle_increment = fov_rad / beams;
  scan.angle_min = -0.5 * fov_rad + 0.5 * scan.angle_increment;
  scan.ranges.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i) {
    const double a = pose.yaw() + scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : world.walls) best = std::min(best, RayHit(pose.translation(), d, s));
    if (best <= max_range && rng != nullptr && range_sigma > 0) best += range_sigma * rng->Next();
    scan.ranges[static_cast<std::size_t>(i)] =
        best <= max_range ? static_cast<float>(best) : std::numeric_limits<float>::infinity();
  }
  return scan;
}

std::vector<Pose2> CorridorTour(double side, double width, double step, int laps) {
  // The centre line is a square of side (side - width) starting at (width/2, width/2).
  const double h = 0.5 * width, len = side - width;
  const Eigen::Vector2d corners[4] = {{h, h}, {h + len, h}, {h + len, h + len}, {h, h + len}};
  std::vector<Pose2> poses;
  for (int lap = 0; lap < laps; ++lap) {
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::Vector2d a = corners[leg], b = corners[(leg + 1) % 4];
      const double yaw = leg * std::numbers::pi / 2;
      const int n = static_cast<int>(std::round(len / step));
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
        poses.emplace_back(p.x(), p.y(), yaw);
      }
      // Turn in place at the corner in three steps.
      for (int k = 1; k <= 3; ++k) {
        poses.emplace_back(b.x(), b.y(), yaw + k * std::numbers::pi / 6);
      }
    }
  }
  return poses;
}

}  // namespace autochair::nav::slam::testing
