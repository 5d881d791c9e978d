#include "nav/doors/door_path.h"

#include <algorithm>
#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav::doors {

std::vector<Pose2> DoorPath(const Pose2& start, const Eigen::Vector2d& centre,
                            const Eigen::Vector2d& axis, const DoorPathOptions& options,
                            const std::optional<Eigen::Vector2d>& square,
                            const std::function<bool(const Eigen::Vector2d&)>& can_turn) {
  const Eigen::Vector2d a = axis.normalized();
  DoorPathOptions o = options;
  if (square && square->norm() > 1e-9) {
    const double stretch = 1.0 / std::max(std::abs(a.dot(square->normalized())), 0.5);
    o.approach_m *= stretch;
    o.min_approach_m *= stretch;
    o.max_approach_m *= stretch;
    o.exit_m *= stretch;
  }
  const double yaw = std::atan2(a.y(), a.x());
  const Eigen::Vector2d f = start.translation() - centre;
  const double along = f.dot(a);
  const double across = a.x() * f.y() - a.y() * f.x();
  const bool on_line = std::abs(across) < o.on_line_m &&
                       std::abs(NormalizeAngle(start.yaw() - yaw)) < o.on_line_rad && along < 0;
  const Eigen::Vector2d exit = centre + o.exit_m * a;
  std::vector<Eigen::Vector2d> corners{start.translation()};
  if (along > -o.commit_m) {
    corners.push_back(exit);
  } else if (!on_line) {
    // The run starts approach_m before the opening, or where the chair is when nearer (then it
    // steps sideways onto the line), never closer than min_approach_m.
    double run = std::max(o.min_approach_m, std::min(o.approach_m, -along));
    if (can_turn) {
      for (double r = run; r <= std::max(run, o.max_approach_m) + 1e-9; r += kRunStep) {
        if (can_turn(centre - r * a)) {
          run = r;
          break;
        }
      }
    }
    corners.push_back(centre - run * a);
  }
  if (along <= -o.commit_m) {
    corners.push_back(centre);
    corners.push_back(exit);
  }

  std::vector<Pose2> poses{start};
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Eigen::Vector2d d = corners[i] - corners[i - 1];
    const double length = d.norm();
    if (length < 1e-6) continue;
    const double heading = std::atan2(d.y(), d.x());
    const int steps = std::max(1, static_cast<int>(std::ceil(length / o.spacing_m)));
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Vector2d p = corners[i - 1] + (static_cast<double>(k) / steps) * d;
      poses.emplace_back(p.x(), p.y(), heading);
    }
  }
  poses.back() = Pose2(poses.back().x(), poses.back().y(), yaw);
  return poses;
}

}  // namespace autochair::nav::doors
