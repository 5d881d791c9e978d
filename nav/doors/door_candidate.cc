#include "nav/doors/door_candidate.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::doors {
namespace {

// The cosine of the leaf's angle from the wall, measured from the hinge toward the opening's
// other edge: positive when the leaf leans over the opening.
float LeanCosine(const DoorCandidate& c) {
  if (!c.leaf_direction) return 0.0f;
  const Eigen::Vector2f inward = c.hinge_left ? c.line.direction() : -c.line.direction();
  return c.leaf_direction->normalized().dot(inward);
}

}  // namespace

Eigen::Vector2f PassageAxis(const DoorCandidate& c) {
  const Eigen::Vector2f through = -c.line.normal;
  if (LeanCosine(c) <= 0.0f) return through;
  const Eigen::Vector2f d = c.leaf_direction->normalized();
  return d.dot(through) >= 0.0f ? d : Eigen::Vector2f(-d);
}

float PassageWidth(const DoorCandidate& c) {
  const float cosine = std::clamp(LeanCosine(c), 0.0f, 1.0f);
  return c.width() * std::sqrt(1.0f - cosine * cosine);
}

}  // namespace autochair::nav::doors
