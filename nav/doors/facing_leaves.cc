#include "nav/doors/facing_leaves.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "nav/doors/door_edges.h"

namespace autochair::nav::doors {
namespace {

// One leaf of a pair: its wall view, segment and where its ends are.
struct Leaf {
  const WallView* view = nullptr;
  const WallSegment* segment = nullptr;
  int far_side = +1;                              // +1: the far end is the segment's t_max
  Eigen::Vector2f far = Eigen::Vector2f::Zero();  // the far end (hinge), on the visible face
  float near_u = 0.0f, far_u = 0.0f;              // ends along the pair's common direction, m
  int support = 0;                                // points behind the far end's estimate
};

// Whether another segment of the leaf's plane, at least `min_length` long, starts within `clear`
// past its far end: the wall goes on there (a corridor, cut by a gap), the leaf's end is no
// hinge. Shorter pieces are the frame's and the wall's end faces beside the hinge; a wall going
// on within the camera's range shows more than that.
bool PlaneGoesOn(const Leaf& leaf, float clear, float min_length) {
  const WallSegment& s = *leaf.segment;
  for (const WallSegment& other : leaf.view->segments) {
    if (&other == &s || other.t_max - other.t_min < min_length) continue;
    const float gap = leaf.far_side > 0 ? other.t_min - s.t_max : s.t_min - other.t_max;
    if (gap >= 0.0f && gap < clear) return true;
  }
  return false;
}

std::optional<Leaf> MakeLeaf(const WallView& view, const WallSegment& s, const Eigen::Vector2f& u,
                             const DoorOptions& options) {
  const float length = s.t_max - s.t_min;
  if (length < options.min_leaf_length || length > options.facing_max_leaf_length) {
    return std::nullopt;
  }
  Leaf leaf{&view, &s};
  leaf.far_side = view.line.direction().dot(u) >= 0.0f ? +1 : -1;
  const EdgeEstimate end = EstimateSegmentEnd(view, s, leaf.far_side, CoarsePad(options), options);
  leaf.far = view.line.PointAt(end.t);
  leaf.support = end.support;
  const Eigen::Vector2f near = view.line.PointAt(leaf.far_side > 0 ? s.t_min : s.t_max);
  leaf.near_u = u.dot(near);
  leaf.far_u = u.dot(leaf.far);
  return leaf;
}

}  // namespace

std::vector<DoorCandidate> FacingLeavesCandidates(const WallView& a, const WallView& b,
                                                  const Eigen::Vector2f& viewpoint,
                                                  const DoorOptions& options) {
  std::vector<DoorCandidate> out;
  const auto max_sine = static_cast<float>(
      std::sin(options.facing_parallel_tolerance_deg * std::numbers::pi / 180.0));
  const Eigen::Vector2f da = a.line.direction();
  Eigen::Vector2f db = b.line.direction();
  if (std::abs(da.x() * db.y() - da.y() * db.x()) > max_sine) return out;
  if (da.dot(db) < 0.0f) db = -db;
  const auto thickness = static_cast<float>(options.leaf_thickness);
  const auto max_range = static_cast<float>(options.facing_max_end_range);
  const auto clear = static_cast<float>(options.facing_clear_beyond_m);
  const auto min_leaf = static_cast<float>(options.min_leaf_length);
  for (const WallSegment& sa : a.segments) {
    for (const WallSegment& sb : b.segments) {
      // The pair's common direction, away from the viewpoint (toward the hinges).
      const Eigen::Vector2f mid = 0.25f * (a.line.PointAt(sa.t_min) + a.line.PointAt(sa.t_max) +
                                           b.line.PointAt(sb.t_min) + b.line.PointAt(sb.t_max));
      Eigen::Vector2f u = (da + db).normalized();
      if (u.dot(mid - viewpoint) < 0.0f) u = -u;
      std::optional<Leaf> la = MakeLeaf(a, sa, u, options);
      std::optional<Leaf> lb = MakeLeaf(b, sb, u, options);
      if (!la || !lb) continue;
      const float overlap = std::min(la->far_u, lb->far_u) - std::max(la->near_u, lb->near_u);
      if (overlap < options.facing_min_overlap) continue;
      if ((la->far - viewpoint).norm() > max_range || (lb->far - viewpoint).norm() > max_range) {
        continue;
      }
      if (PlaneGoesOn(*la, clear, min_leaf) || PlaneGoesOn(*lb, clear, min_leaf)) continue;
      // A leaf whose visible face is its outer one (the other leaf lies behind that face): the
      // clear opening starts a leaf's thickness further in.
      for (Leaf* leaf : {&*la, &*lb}) {
        const Leaf& other = leaf == &*la ? *lb : *la;
        if (leaf->view->line.Across(other.far) < 0.0f) {
          leaf->far -= thickness * leaf->view->line.normal;
        }
      }
      // The opening's line through the hinges, its normal toward the viewpoint.
      const Eigen::Vector2f along = lb->far - la->far;
      if (along.norm() < 1e-3f) continue;
      // The hinges lie on one wall line, each leaf about square to it (open 90 degrees, give
      // or take the tolerance): the line through the far ends is the door's, not a diagonal
      // between two walls' ends at different depths.
      const Eigen::Vector2f hinge_line = along.normalized();
      if (std::abs(hinge_line.dot(da)) > max_sine || std::abs(hinge_line.dot(db)) > max_sine) {
        continue;
      }
      Eigen::Vector2f n(-along.y(), along.x());
      n.normalize();
      if (n.dot(viewpoint - la->far) < 0.0f) n = -n;
      DoorCandidate c;
      c.line = WallLine{n, n.dot(la->far)};
      const float ta = c.line.Along(la->far), tb = c.line.Along(lb->far);
      const bool a_left = ta < tb;
      c.t_left = std::min(ta, tb);
      c.t_right = std::max(ta, tb);
      const float width = c.width();
      if (width < options.min_candidate_width || width > options.max_width) continue;
      c.kind = DoorKind::kFacingLeaves;
      c.support_left = a_left ? la->support : lb->support;
      c.support_right = a_left ? lb->support : la->support;
      c.points_used =
          CountBandPoints(a, sa, CoarsePad(options)) + CountBandPoints(b, sb, CoarsePad(options));
      c.leaf = a_left ? a.line : b.line;
      c.other_leaf = a_left ? b.line : a.line;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace autochair::nav::doors
