#pragma once

#include <algorithm>
#include <optional>

#include "nav/doors/door_options.h"
#include "nav/doors/door_types.h"
#include "nav/doors/wall_line.h"

namespace autochair::nav::doors {

// An opening proposed by a pair of wall segments, before validation.
struct DoorCandidate {
  WallLine line;        // the wall the opening is in
  float t_left = 0.0f;  // along-wall edges, t_left < t_right, m
  float t_right = 0.0f;
  DoorKind kind = DoorKind::kSinglePlane;
  int support_left = 0;  // points behind each edge estimate
  int support_right = 0;
  int points_used = 0;           // full-resolution points of the segments (and leaf) involved
  std::optional<WallLine> leaf;  // double-plane: the leaf's plane, which may hide its hinge side;
                                 // facing leaves: the left leaf's plane
  // Double-plane: unit direction from the hinge along the leaf, toward its free end.
  std::optional<Eigen::Vector2f> leaf_direction;
  bool hinge_left = false;             // double-plane: the hinge is the left edge (t_left)
  std::optional<WallLine> other_leaf;  // facing leaves: the right leaf's plane

  float width() const { return t_right - t_left; }
};

// The way straight through the opening, unit, away from the wall's viewpoint side: the wall's
// -normal, unless a leaf leans over the opening (open less than 90 degrees, on either side):
// then the free passage is the band between the leaf and the line through the other edge
// parallel to it, and the way through runs along the leaf.
Eigen::Vector2f PassageAxis(const DoorCandidate& c);

// The width of that straight passage, m: the clear width, or across a leaning leaf's band
// width * sin(leaf angle from the wall).
float PassageWidth(const DoorCandidate& c);

// How far a voxel centroid may lie inside the points it stands for, m: the margin by which a
// coarse segment's ends are widened to find its full-resolution points.
inline float CoarsePad(const DoorOptions& options) {
  return static_cast<float>(std::max(options.voxel_leaf, 0.0));
}

}  // namespace autochair::nav::doors
