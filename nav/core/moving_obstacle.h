#pragma once

#include <Eigen/Core>

#include "nav/core/time.h"

namespace autochair::nav {

// Something that moves (a person walking), as a disc with a constant velocity: perception's
// tracker estimates it, the local controller avoids where it will be, not where it was.
struct MovingObstacle {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // at `stamp`, map frame, m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
  double radius = 0.25;                                // m
  Time stamp{};

  // Where it is predicted `t` after `stamp`.
  Eigen::Vector2d At(Time t) const { return position + ToSeconds(t - stamp) * velocity; }
};

}  // namespace autochair::nav
