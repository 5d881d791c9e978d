#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "nav/core/status.h"
#include "nav/doors/door_types.h"

namespace autochair::nav::doors {

// One door per opening: of doors whose walls are within 15 degrees and whose centres are closer
// than half the wider one's width, keeps the most confident (the narrower on a tie, the
// conservative measure). The rest are sorted by distance from `viewpoint`.
std::vector<Door> MergeDoors(std::vector<Door> doors, const Eigen::Vector2f& viewpoint);

// The door for "go through the door ahead": among the doors whose centre lies within
// max_bearing_rad of `heading_rad` seen from `point` (any bearing without a heading), the one
// whose centre is nearest `point`. "no_door" when none qualifies.
Result<Door> PickDoor(const std::vector<Door>& doors, const Eigen::Vector2f& point,
                      std::optional<float> heading_rad = std::nullopt,
                      float max_bearing_rad = 1.0f);

}  // namespace autochair::nav::doors
