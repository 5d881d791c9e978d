#pragma once

#include <vector>

#include "nav/core/pose2.h"

namespace autochair::nav::slam {

// The rigid transform truth_T_estimate that best fits the estimated positions onto the true
// ones (least squares over positions, closed form). Both have the same length.
Pose2 AlignRigid2D(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

// Absolute trajectory error: RMS of the position errors after AlignRigid2D, m.
double AteRmse(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth);

struct RelativeError {
  double trans_mean_m = 0.0;
  double rot_mean_deg = 0.0;
  int pairs = 0;
};

// Relative pose error over pose pairs about `travel_m` of true travel apart: for each i, j is
// the first pose after i whose path length from i reaches travel_m; the error of the pair is
// the difference between the true and the estimated motion from i to j (its translation norm
// and its |rotation|). Independent of any alignment.
RelativeError RelativePoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth,
                                double travel_m = 1.0);

}  // namespace autochair::nav::slam
