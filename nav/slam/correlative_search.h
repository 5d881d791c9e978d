#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/slam/probability_grid.h"

namespace autochair::nav::slam {

// Where to look for a scan's pose around a prediction.
struct SearchWindow {
  double linear_m = 0.1;        // half width of the square of translations, m
  double angular_rad = 0.1;     // half width of the range of rotations, rad
  double angular_step_rad = 0;  // 0: derived from the farthest point and the cell size
  // A prior that breaks ties towards the prediction: the score of a candidate is multiplied by
  // exp(-|dt|^2 / (2 sigma_t^2) - dyaw^2 / (2 sigma_r^2)). Wide by default.
  double prior_sigma_m = 0.5;
  double prior_sigma_rad = 0.5;
};

struct CorrelativeMatch {
  Pose2 pose;          // the best candidate (map_T_base)
  double score = 0.0;  // its mean occupancy probability over the points, 0..1 (prior excluded)
  int candidates = 0;  // poses scored
};

// The angular step at which the farthest point moves by at most one cell: acos(1 - r^2/(2 d^2)).
double AngularStepFor(const std::vector<Eigen::Vector2f>& points, double resolution);

// Exhaustive correlative search: every rotation in the window (at angular_step_rad) and every
// whole-cell translation within linear_m of the prediction, scored by the mean probability of
// the grid cells under the transformed points. points are in the base frame.
CorrelativeMatch CorrelativeSearch(const ProbabilityGrid& grid,
                                   const std::vector<Eigen::Vector2f>& points,
                                   const Pose2& prediction, const SearchWindow& window);

}  // namespace autochair::nav::slam
