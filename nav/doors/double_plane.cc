#include "nav/doors/double_plane.h"

#include <cmath>
#include <numbers>
#include <optional>

#include "nav/doors/door_edges.h"

namespace autochair::nav::doors {
namespace {

// Signed distance from the hinge coordinate to a segment: positive outside it, negative when
// the segment reaches past the hinge.
float HingeGap(const WallSegment& s, float hinge) {
  if (hinge < s.t_min) return s.t_min - hinge;
  if (hinge > s.t_max) return hinge - s.t_max;
  return -std::min(hinge - s.t_min, s.t_max - hinge);
}

// The wall segment nearest the hinge entirely on `side` (+1: larger t) of it.
const WallSegment* NearestOnSide(const std::vector<WallSegment>& segments, float hinge, int side,
                                 float min_length) {
  const WallSegment* best = nullptr;
  for (const WallSegment& s : segments) {
    if (s.t_max - s.t_min < min_length) continue;
    const float gap = side > 0 ? s.t_min - hinge : hinge - s.t_max;
    if (gap <= 0) continue;
    const float best_gap = best == nullptr ? 0
                           : side > 0      ? best->t_min - hinge
                                           : hinge - best->t_max;
    if (best == nullptr || gap < best_gap) best = &s;
  }
  return best;
}

void AddLeafCandidates(const WallView& leaf, const WallView& wall, const Eigen::Vector2f& hinge,
                       const DoorOptions& options, std::vector<DoorCandidate>& out) {
  const float pad = CoarsePad(options);
  const auto max_gap = static_cast<float>(options.hinge_max_gap);
  const auto min_width = static_cast<float>(options.min_candidate_width);
  const auto max_width = static_cast<float>(options.max_width);
  const float hinge_on_leaf = leaf.line.Along(hinge);
  const float hinge_on_wall = wall.line.Along(hinge);
  for (const WallSegment& s : leaf.segments) {
    const float length = s.t_max - s.t_min;
    if (length > max_width || length < options.min_leaf_length) continue;
    if (std::abs(HingeGap(s, hinge_on_leaf)) > max_gap) continue;
    const int leaf_points = CountBandPoints(leaf, s, pad);
    // From the hinge toward the leaf's free end (the segment's farther end from the hinge).
    const float free_sign = 0.5f * (s.t_min + s.t_max) >= hinge_on_leaf ? 1.0f : -1.0f;
    const Eigen::Vector2f leaf_direction = free_sign * leaf.line.direction();
    for (const int side : {+1, -1}) {
      const WallSegment* far = NearestOnSide(wall.segments, hinge_on_wall, side,
                                             static_cast<float>(options.min_segment_length));
      if (far == nullptr) continue;
      const EdgeEstimate edge = EstimateSegmentEnd(wall, *far, -side, pad, options);
      // The plane runs through the leaf's visible face; seen from the hinge side that is the
      // outer face, and the clear opening starts a leaf's thickness further in.
      const bool outer_face = leaf.line.normal.dot(wall.line.direction()) * side < 0;
      const float hinge_edge =
          hinge_on_wall + (outer_face ? side * static_cast<float>(options.leaf_thickness) : 0.0f);
      const float width = side * (edge.t - hinge_edge);
      if (width < min_width || width > max_width) continue;
      DoorCandidate c{wall.line,
                      0,
                      0,
                      DoorKind::kDoublePlane,
                      0,
                      0,
                      leaf_points + CountBandPoints(wall, *far, pad),
                      leaf.line,
                      leaf_direction,
                      side > 0,
                      std::nullopt};
      if (side > 0) {
        c.t_left = hinge_edge;
        c.t_right = edge.t;
        c.support_left = leaf_points;
        c.support_right = edge.support;
      } else {
        c.t_left = edge.t;
        c.t_right = hinge_edge;
        c.support_left = edge.support;
        c.support_right = leaf_points;
      }
      out.push_back(c);
    }
  }
}

}  // namespace

std::vector<DoorCandidate> DoublePlaneCandidates(const WallView& a, const WallView& b,
                                                 const DoorOptions& options) {
  std::vector<DoorCandidate> out;
  const auto min_sine =
      static_cast<float>(std::sin(options.parallel_tolerance_deg * std::numbers::pi / 180.0));
  const std::optional<Eigen::Vector2f> hinge = Intersect(a.line, b.line, min_sine);
  if (!hinge) return out;
  AddLeafCandidates(a, b, *hinge, options, out);
  AddLeafCandidates(b, a, *hinge, options, out);
  return out;
}

}  // namespace autochair::nav::doors
