#include "nav/slam/pose_refinement.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {
namespace {

struct Evaluation {
  double cost = 0.0;
  double mean_probability = 0.0;
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
};

// The cost at x = (x, y, yaw) and, with `derivatives`, J^T J and J^T r.
Evaluation Evaluate(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& points,
                    const Eigen::Vector3d& x, const Pose2& prior, const PoseRefinementOptions& o,
                    bool derivatives) {
  Evaluation e;
  const double c = std::cos(x.z()), s = std::sin(x.z());
  const double w = o.occupied_weight / std::sqrt(static_cast<double>(points.size()));
  double sum_p = 0.0;
  for (const Eigen::Vector2f& pf : points) {
    const Eigen::Vector2d rp(c * pf.x() - s * pf.y(), s * pf.x() + c * pf.y());
    Eigen::Vector2d g;
    const double p = grid.Interpolate(rp + x.head<2>(), derivatives ? &g : nullptr);
    sum_p += p;
    const double r = w * (1.0 - p);
    e.cost += r * r;
    if (derivatives) {
      // d(rp)/dyaw = (-rp.y, rp.x); the residual falls as p rises.
      const Eigen::Vector3d j(-w * g.x(), -w * g.y(), -w * (g.x() * -rp.y() + g.y() * rp.x()));
      e.jtj.noalias() += j * j.transpose();
      e.jtr += j * r;
    }
  }
  e.mean_probability = sum_p / static_cast<double>(points.size());
  const Eigen::Vector3d prior_r(o.translation_weight * (x.x() - prior.x()),
                                o.translation_weight * (x.y() - prior.y()),
                                o.rotation_weight * NormalizeAngle(x.z() - prior.yaw()));
  e.cost += prior_r.squaredNorm();
  if (derivatives) {
    const Eigen::Vector3d d(o.translation_weight, o.translation_weight, o.rotation_weight);
    e.jtj.diagonal() += d.cwiseProduct(d);
    e.jtr += d.cwiseProduct(prior_r);
  }
  return e;
}

}  // namespace

Status PoseRefinementOptions::Validate() const { return CheckOptionRanges(*this); }

RefinedPose RefinePose(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& points,
                       const Pose2& initial, const Pose2& prior,
                       const PoseRefinementOptions& options) {
  RefinedPose out;
  out.pose = initial;
  if (points.empty() || grid.empty()) return out;
  Eigen::Vector3d x(initial.x(), initial.y(), initial.yaw());
  Evaluation e = Evaluate(grid, points, x, prior, options, true);
  double lambda = 1e-3;
  for (int it = 0; it < options.max_iterations; ++it) {
    out.iterations = it + 1;
    Eigen::Matrix3d a = e.jtj;
    a.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = a.ldlt().solve(-e.jtr);
    if (!step.allFinite()) break;
    const Eigen::Vector3d candidate = x + step;
    const Evaluation next = Evaluate(grid, points, candidate, prior, options, true);
    if (next.cost < e.cost) {
      x = candidate;
      e = next;
      lambda = std::max(1e-7, lambda * 0.3);
      if (step.head<2>().norm() < options.min_step && std::abs(step.z()) < options.min_step) {
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) break;
    }
  }
  out.pose = Pose2(x.x(), x.y(), x.z());
  out.cost = e.cost;
  out.mean_probability = e.mean_probability;
  return out;
}

}  // namespace autochair::nav::slam
