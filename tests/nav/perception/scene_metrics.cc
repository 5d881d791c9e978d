#include "tests/nav/perception/scene_metrics.h"

#include <cmath>
#include <set>
#include <utility>

namespace autochair::nav::perception::testing {
namespace {

using Cell = std::pair<int, int>;

Cell CellOf(const Eigen::Vector2f& p, double cell) {
  return {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell))};
}

std::set<Cell> CellsWithin(const std::vector<Eigen::Vector2f>& points, double cell,
                           double max_distance) {
  std::set<Cell> out;
  for (const Eigen::Vector2f& p : points) {
    if (p.norm() <= max_distance) out.insert(CellOf(p, cell));
  }
  return out;
}

bool Near(const std::set<Cell>& cells, const Cell& c, int tolerance) {
  for (int dx = -tolerance; dx <= tolerance; ++dx) {
    for (int dy = -tolerance; dy <= tolerance; ++dy) {
      if (cells.count({c.first + dx, c.second + dy})) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Eigen::Vector2f> TruthCells(const RenderedFrame& frame, PointLabel label, double cell,
                                        double min_depth, double max_depth) {
  std::set<Cell> cells;
  for (std::size_t i = 0; i < frame.truth.size(); ++i) {
    if (!frame.hit[i] || frame.truth[i] != label) continue;
    if (frame.truth_depth[i] < min_depth || frame.truth_depth[i] > max_depth) continue;
    cells.insert(CellOf(frame.truth_point[i].head<2>(), cell));
  }
  if (label == PointLabel::kDropOff) {
    for (const Eigen::Vector3f& e : frame.truth_dropoff_edges)
      cells.insert(CellOf(e.head<2>(), cell));
  }
  std::vector<Eigen::Vector2f> out;
  for (const Cell& c : cells) {
    out.emplace_back((c.first + 0.5) * cell, (c.second + 0.5) * cell);
  }
  return out;
}

CellScore ScoreCells(const std::vector<Eigen::Vector2f>& detected,
                     const std::vector<Eigen::Vector2f>& truth, double cell, double max_distance,
                     int tolerance) {
  const std::set<Cell> d = CellsWithin(detected, cell, max_distance);
  const std::set<Cell> t = CellsWithin(truth, cell, max_distance);
  CellScore score;
  score.truth = static_cast<int>(t.size());
  score.detected = static_cast<int>(d.size());
  int found = 0;
  for (const Cell& c : t) found += Near(d, c, tolerance) ? 1 : 0;
  int correct = 0;
  for (const Cell& c : d) correct += Near(t, c, tolerance) ? 1 : 0;
  if (!t.empty()) score.recall = static_cast<double>(found) / t.size();
  if (!d.empty()) score.precision = static_cast<double>(correct) / d.size();
  return score;
}

double GroundFalseObstacleRate(const std::vector<Eigen::Vector2f>& detected_obstacles,
                               const std::vector<Eigen::Vector2f>& truth_ground,
                               const std::vector<Eigen::Vector2f>& truth_blocked, double cell,
                               double max_distance, int tolerance) {
  const std::set<Cell> ground = CellsWithin(truth_ground, cell, max_distance);
  const std::set<Cell> blocked = CellsWithin(truth_blocked, cell, max_distance);
  if (ground.empty()) return 0.0;
  int false_obstacles = 0;
  for (const Cell& c : CellsWithin(detected_obstacles, cell, max_distance)) {
    if (ground.count(c) && !Near(blocked, c, tolerance)) ++false_obstacles;
  }
  return static_cast<double>(false_obstacles) / ground.size();
}

}  // namespace autochair::nav::perception::testing
