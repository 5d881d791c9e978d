#include "nav/doors/door_validation.h"

#include <algorithm>

namespace autochair::nav::doors {
namespace {

// Points that give an edge full weight in the confidence.
constexpr float kFullSupport = 20.0f;

// Whether p lies left of the directed line a -> b by more than margin.
bool LeftOf(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& p,
            float margin) {
  const Eigen::Vector2f d = (b - a).normalized();
  const Eigen::Vector2f q = p - a;
  return d.x() * q.y() - d.y() * q.x() > margin;
}

float Headroom(int count, int limit) {
  return 1.0f - static_cast<float>(count) / static_cast<float>(limit + 1);
}

}  // namespace

OpeningCounts CountOpening(const DoorCandidate& c, const std::vector<Eigen::Vector3f>& points,
                           const Eigen::Vector2f& viewpoint, const DoorOptions& options) {
  OpeningCounts counts;
  const auto margin = static_cast<float>(options.opening_margin);
  const auto depth = static_cast<float>(options.opening_depth);
  const auto band_lo = static_cast<float>(options.band_min_z);
  const auto band_hi = static_cast<float>(options.band_max_z);
  const auto header = static_cast<float>(options.min_header_height);
  const float t_lo = c.t_left + margin;
  const float t_hi = c.t_right - margin;
  const Eigen::Vector2f left = c.line.PointAt(c.t_left);
  const Eigen::Vector2f right = c.line.PointAt(c.t_right);
  const float view_across = c.line.Across(viewpoint);
  // A leaf hides the strip behind it from one side; that is its hinge edge, not an occluder.
  const auto leaf_band = static_cast<float>(options.ransac_distance);
  // The leaf itself, from its hinge on: a leaf open less than 90 degrees sweeps over the
  // opening's box on its side, but it is the door, not something standing in it.
  const Eigen::Vector2f hinge = c.line.PointAt(c.hinge_left ? c.t_left : c.t_right);
  auto on_leaf = [&](const Eigen::Vector2f& p) {
    return c.leaf && c.leaf_direction && std::abs(c.leaf->Across(p)) <= leaf_band &&
           (p - hinge).dot(*c.leaf_direction) > -leaf_band;
  };
  for (const Eigen::Vector3f& p3 : points) {
    if (p3.z() >= header) continue;
    const Eigen::Vector2f p = p3.head<2>();
    const float across = c.line.Across(p);
    if (std::abs(across) <= depth) {
      const float t = c.line.Along(p);
      if (t <= t_lo || t >= t_hi || on_leaf(p)) continue;
      ++(p3.z() < band_hi ? counts.stray : counts.header);
    } else if (across > depth && across < view_across && p3.z() >= band_lo &&
               !(c.leaf && std::abs(c.leaf->Across(p)) <= leaf_band) &&
               !(c.other_leaf && std::abs(c.other_leaf->Across(p)) <= leaf_band)) {
      // Seen from the viewpoint, the left edge is on the left: inside the view triangle means
      // right of the ray to the left edge and left of the ray to the right edge.
      if (LeftOf(viewpoint, right, p, margin) && LeftOf(left, viewpoint, p, margin)) {
        ++counts.occluders;
      }
    }
  }
  return counts;
}

std::string_view VerdictCode(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOccluded:
      return "no_door";
    case Verdict::kBlocked:
      return "blocked";
    case Verdict::kLowHeader:
      return "low_header";
    case Verdict::kTooNarrow:
      return "too_narrow";
    case Verdict::kDoor:
      return "ok";
  }
  return "no_door";
}

Validation ValidateCandidate(const DoorCandidate& c, const OpeningCounts& counts, float min_width,
                             const DoorOptions& options) {
  Validation v;
  v.confidence = std::min(1.0f, static_cast<float>(c.support_left) / kFullSupport) *
                 std::min(1.0f, static_cast<float>(c.support_right) / kFullSupport);
  if (counts.occluders > options.max_stray_points) return v;
  v.confidence *= Headroom(counts.occluders, options.max_stray_points);
  v.verdict = Verdict::kBlocked;
  if (counts.stray > options.max_stray_points) return v;
  v.confidence *= Headroom(counts.stray, options.max_stray_points);
  v.verdict = Verdict::kLowHeader;
  if (counts.header > options.max_header_points) return v;
  v.confidence *= Headroom(counts.header, options.max_header_points);
  v.verdict = Verdict::kTooNarrow;
  if (PassageWidth(c) < min_width) return v;
  v.verdict = Verdict::kDoor;
  return v;
}

}  // namespace autochair::nav::doors
