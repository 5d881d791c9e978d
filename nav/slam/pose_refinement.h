#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/slam/probability_grid.h"

namespace autochair::nav::slam {

// Sub-cell refinement of a scan's pose on the bilinear-interpolated grid: Gauss-Newton with
// Levenberg damping on
//   sum_i (w_o^2 / N) (1 - P(T p_i))^2 + w_t^2 |t - t_prior|^2 + w_r^2 (yaw - yaw_prior)^2,
// so that a scan that constrains a direction poorly (a long corridor) stays near the prior.
struct PoseRefinementOptions {
  double occupied_weight = 1.0;     // w_o: weight of the points' misfit
  double translation_weight = 2.0;  // w_t: pull towards the prior's translation, 1/m
  double rotation_weight = 2.0;     // w_r: pull towards the prior's heading, 1/rad
  int max_iterations = 20;          // Gauss-Newton steps at most
  double min_step = 1e-5;           // stop when a step moves less than this (m, rad)

  template <class V>
  void VisitFields(V& v) {
    v.Field("occupied_weight", occupied_weight, "weight of the points' misfit", Range{1e-3, 1e3});
    v.Field("translation_weight", translation_weight, "pull towards the prior translation, 1/m",
            Range{0, 1e4});
    v.Field("rotation_weight", rotation_weight, "pull towards the prior heading, 1/rad",
            Range{0, 1e4});
    v.Field("max_iterations", max_iterations, "refinement steps at most", Range{0, 1000});
    v.Field("min_step", min_step, "convergence threshold, m and rad", Range{0, 1});
  }
  Status Validate() const;
};

struct RefinedPose {
  Pose2 pose;
  double cost = 0.0;              // the final cost
  double mean_probability = 0.0;  // mean interpolated probability under the points, 0..1
  int iterations = 0;
};

// Refines `initial`; `prior` anchors the weighted pose terms. points in the base frame.
RefinedPose RefinePose(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& points,
                       const Pose2& initial, const Pose2& prior,
                       const PoseRefinementOptions& options);

}  // namespace autochair::nav::slam
