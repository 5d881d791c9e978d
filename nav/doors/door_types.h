#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace autochair::nav::doors {

// How the opening was found: a gap in one wall (hall entrances, doors opening away), a
// hinged leaf protruding from the wall, whose plane meets the wall's at the hinge, or the two
// leaves of a double doorway facing each other, hiding the wall beside both edges.
enum class DoorKind { kSinglePlane, kDoublePlane, kFacingLeaves };

constexpr std::string_view DoorKindName(DoorKind kind) {
  switch (kind) {
    case DoorKind::kSinglePlane:
      return "single_plane";
    case DoorKind::kDoublePlane:
      return "double_plane";
    case DoorKind::kFacingLeaves:
      return "facing_leaves";
  }
  return "single_plane";
}

// A doorway found in a cloud, everything in the cloud's frame (z up), metres. Edges lie on the
// wall's face at floor level; "left" is on the left of someone at the viewpoint looking
// through the door (along -normal).
struct Door {
  Eigen::Vector2f left = Eigen::Vector2f::Zero();
  Eigen::Vector2f right = Eigen::Vector2f::Zero();
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();   // midpoint of the edges
  float width_m = 0.0f;                               // |left - right|, the clear opening
  Eigen::Vector2f normal = Eigen::Vector2f::UnitX();  // unit, pointing toward the viewpoint
  // The straight way through, unit, away from the viewpoint: -normal, or along a leaf that leans
  // over the opening (open less than 90 degrees), which leaves passage_width_m across it.
  Eigen::Vector2f axis = -Eigen::Vector2f::UnitX();
  float passage_width_m = 0.0f;  // m, at most width_m
  DoorKind kind = DoorKind::kSinglePlane;
  float confidence = 0.0f;  // 0..1: edge support and emptiness of the opening
  int points_used = 0;      // wall (and leaf) points behind the edges, input resolution
};

// Optional limit on the input: points farther than max_distance along axis from origin are
// dropped, so a wall seen beyond the door is not taken for it (cut by the distance driven as
// the chair advances).
struct ApproachCut {
  Eigen::Vector2f origin = Eigen::Vector2f::Zero();
  Eigen::Vector2f axis = Eigen::Vector2f::UnitX();  // normalised by the detector
  float max_distance = 0.0f;                        // m
};

// Per-call inputs besides the cloud.
struct DetectRequest {
  Eigen::Vector2f viewpoint = Eigen::Vector2f::Zero();  // door normals point toward it
  std::optional<ApproachCut> cut;
};

}  // namespace autochair::nav::doors
