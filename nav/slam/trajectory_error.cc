#include "nav/slam/trajectory_error.h"

#include <cassert>
#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::slam {

Pose2 AlignRigid2D(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  assert(estimate.size() == truth.size());
  if (estimate.empty()) return Pose2();
  Eigen::Vector2d mean_e = Eigen::Vector2d::Zero(), mean_t = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    mean_e += estimate[i].translation();
    mean_t += truth[i].translation();
  }
  mean_e /= static_cast<double>(estimate.size());
  mean_t /= static_cast<double>(truth.size());
  // The rotation maximising sum t_i . R e_i (centred): atan2 of the summed cross and dot terms.
  double cross = 0.0, dot = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector2d e = estimate[i].translation() - mean_e;
    const Eigen::Vector2d t = truth[i].translation() - mean_t;
    cross += e.x() * t.y() - e.y() * t.x();
    dot += e.dot(t);
  }
  const double yaw = std::atan2(cross, dot);
  const Eigen::Vector2d shift = mean_t - Eigen::Rotation2Dd(yaw) * mean_e;
  return Pose2(shift.x(), shift.y(), yaw);
}

double AteRmse(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  if (estimate.empty()) return 0.0;
  const Pose2 align = AlignRigid2D(estimate, truth);
  double sum = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    sum += (align * estimate[i].translation() - truth[i].translation()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(estimate.size()));
}

RelativeError RelativePoseError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth,
                                double travel_m) {
  assert(estimate.size() == truth.size());
  RelativeError out;
  const std::size_t n = truth.size();
  // cumulative[i]: true path length from pose 0 to pose i.
  std::vector<double> cumulative(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    cumulative[i] =
        cumulative[i - 1] + (truth[i].translation() - truth[i - 1].translation()).norm();
  }
  double trans = 0.0, rot = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    j = std::max(j, i + 1);
    while (j < n && cumulative[j] - cumulative[i] < travel_m) ++j;
    if (j >= n) break;
    const Pose2 error = Pose2::Between(Pose2::Between(truth[i], truth[j]),
                                       Pose2::Between(estimate[i], estimate[j]));
    trans += std::hypot(error.x(), error.y());
    rot += std::abs(RadToDeg(error.yaw()));
    ++out.pairs;
  }
  if (out.pairs > 0) {
    out.trans_mean_m = trans / out.pairs;
    out.rot_mean_deg = rot / out.pairs;
  }
  return out;
}

}  // namespace autochair::nav::slam
