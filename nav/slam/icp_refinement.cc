#include "nav/slam/icp_refinement.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {

Status IcpOptions::Validate() const { return CheckOptionRanges(*this); }

IcpResult RefineIcp(const HitMoments& map, const std::vector<Eigen::Vector2f>& points,
                    const Pose2& initial, const PosePrior& prior, const IcpOptions& o) {
  IcpResult out;
  out.pose = initial;
  Eigen::Vector3d x(initial.x(), initial.y(), initial.yaw());
  const double wp = 1.0 / (o.point_sigma_m * o.point_sigma_m);
  const double wt = 1.0 / (prior.sigma_m * prior.sigma_m);
  const double wr = 1.0 / (prior.sigma_rad * prior.sigma_rad);
  HitMoments::Surface s;
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double c = std::cos(x.z()), sn = std::sin(x.z());
    int pairs = 0;
    // One residual r with Jacobian j, Huber-weighted.
    auto add = [&](double r, const Eigen::Vector3d& j) {
      const double a = std::abs(r);
      const double w = wp * (a <= o.huber_m ? 1.0 : o.huber_m / a);
      h.noalias() += w * j * j.transpose();
      g += w * r * j;
    };
    for (const Eigen::Vector2f& pf : points) {
      const Eigen::Vector2d rp(c * pf.x() - sn * pf.y(), sn * pf.x() + c * pf.y());
      const Eigen::Vector2d q = rp + x.head<2>();
      if (!map.SurfaceAt(q, o.min_returns, s)) continue;
      const Eigen::Vector2d d = q - s.mean;
      if (d.norm() > o.max_distance_m) continue;
      const Eigen::Vector2d dq_dyaw(-rp.y(), rp.x());
      ++pairs;
      if (!s.normal.isZero()) {
        add(s.normal.dot(d), Eigen::Vector3d(s.normal.x(), s.normal.y(), s.normal.dot(dq_dyaw)));
      } else {
        add(d.x(), Eigen::Vector3d(1, 0, dq_dyaw.x()));
        add(d.y(), Eigen::Vector3d(0, 1, dq_dyaw.y()));
      }
    }
    out.pairs = pairs;
    if (pairs < o.min_pairs) break;
    h(0, 0) += wt;
    h(1, 1) += wt;
    h(2, 2) += wr;
    g += Eigen::Vector3d(wt * (x.x() - prior.pose.x()), wt * (x.y() - prior.pose.y()),
                         wr * NormalizeAngle(x.z() - prior.pose.yaw()));
    const Eigen::Vector3d step = h.ldlt().solve(-g);
    if (!step.allFinite()) break;
    x += step;
    out.iterations = it + 1;
    if (step.head<2>().norm() < o.min_step && std::abs(step.z()) < o.min_step) break;
  }
  out.pose = Pose2(x.x(), x.y(), x.z());
  return out;
}

}  // namespace autochair::nav::slam
