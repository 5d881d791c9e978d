#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/slam/hit_moments.h"

namespace autochair::nav::slam {

// ICP-style refinement of a scan's pose against the exact returns of a submap (HitMoments):
// each point is paired with the local wall around it (point-to-line; point-to-point at corners
// and posts), and Gauss-Newton minimises, with a Huber kernel on the points,
//   sum_i rho(r_i / point_sigma) + |t - t_prior|^2 / sigma_t^2 + (yaw - yaw_prior)^2 / sigma_r^2,
// the pairs found anew at each step. The prior (odometry's prediction and its sigmas) keeps
// directions the walls leave free (a long corridor's axis) where odometry puts them.
struct IcpOptions {
  int max_iterations = 8;  // Gauss-Newton steps at most
  // The weight of one point, as a noise sigma, m. Not the range noise (1 cm on a SICK): pairs
  // along one wall err together (the truth of real logs, motion during the sweep, walls that
  // are not lines), so a scan holds far less information than its point count says. Trades
  // local accuracy for drift: on the Intel log with the odometry, 0.01 / 0.05 / 0.1
  // give rpe_trans_mean_m 0.032 / 0.026 / 0.022 and ate_rmse_m 0.55 / 0.62 / 1.03.
  double point_sigma_m = 0.1;
  double huber_m = 0.02;        // residuals beyond this count linearly, m
  double max_distance_m = 0.1;  // a point farther than this from its pair is unpaired, m
  int min_returns = 3;          // a local wall needs this many returns around the point
  int min_pairs = 10;           // fewer pairs: the pose is left as it was
  double min_step = 1e-5;       // stop when a step moves less than this (m, rad)

  template <class V>
  void VisitFields(V& v) {
    v.Field("max_iterations", max_iterations, "ICP steps at most", Range{0, 100});
    v.Field("point_sigma_m", point_sigma_m, "range noise of the returns, m", Range{1e-4, 1});
    v.Field("huber_m", huber_m, "residuals beyond this count linearly, m", Range{1e-4, 1});
    v.Field("max_distance_m", max_distance_m, "farthest pairing, m", Range{0.01, 1});
    v.Field("min_returns", min_returns, "returns needed around a point to pair it", Range{1, 1000});
    v.Field("min_pairs", min_pairs, "pairs needed to move the pose", Range{1, 100000});
    v.Field("min_step", min_step, "convergence threshold, m and rad", Range{0, 1});
  }
  Status Validate() const;
};

// Where odometry says the pose is, and how sure it is.
struct PosePrior {
  Pose2 pose;
  double sigma_m = 1.0;    // per axis, m
  double sigma_rad = 1.0;  // rad
};

struct IcpResult {
  Pose2 pose;
  int pairs = 0;  // at the last step
  int iterations = 0;
};

IcpResult RefineIcp(const HitMoments& map, const std::vector<Eigen::Vector2f>& points,
                    const Pose2& initial, const PosePrior& prior, const IcpOptions& options);

}  // namespace autochair::nav::slam
