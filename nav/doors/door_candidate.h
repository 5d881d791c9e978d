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
  std::optional<WallLine> leaf;  // double-plane: the leaf's plane, which may hide its hinge side

  float width() const { return t_right - t_left; }
};

// How far a voxel centroid may lie inside the points it stands for, m: the margin by which a
// coarse segment's ends are widened to find its full-resolution points.
inline float CoarsePad(const DoorOptions& options) {
  return static_cast<float>(std::max(options.voxel_leaf, 0.0));
}

}  // namespace autochair::nav::doors
