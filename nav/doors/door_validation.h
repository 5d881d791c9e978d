#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "nav/doors/door_candidate.h"
#include "nav/doors/door_options.h"

namespace autochair::nav::doors {

// Points found in and in front of a candidate's opening (full-resolution cloud).
struct OpeningCounts {
  int stray = 0;      // inside the opening (inset by opening_margin, opening_depth either side
                      // of the wall), floor_clearance..band_max_z: something stands in it
  int header = 0;     // same box, band_max_z..min_header_height: a header or lintel too low
  int occluders = 0;  // between the viewpoint and the opening, band_min_z..min_header_height,
                      // more than opening_depth in front of the wall: the "gap" may be a shadow
};

OpeningCounts CountOpening(const DoorCandidate& candidate,
                           const std::vector<Eigen::Vector3f>& points,
                           const Eigen::Vector2f& viewpoint, const DoorOptions& options);

// Why a candidate is not a door, in the order the checks run; a later check failed means a more
// door-like candidate (its reason is the one worth reporting when no door is found).
enum class Verdict { kOccluded, kBlocked, kLowHeader, kTooNarrow, kDoor };

// The status code of a failed verdict: "no_door" (occluded: no evidence), "blocked",
// "low_header", "too_narrow".
std::string_view VerdictCode(Verdict verdict);

struct Validation {
  Verdict verdict = Verdict::kOccluded;
  float confidence = 0.0f;  // 0..1
};

// Step 3, in order: nothing hides the opening, nothing stands in it (a candidate's own leaf
// does not count), no header below min_header_height, and a straight passage (PassageWidth) at
// least min_width (the chair's width plus width_margin) wide.
// Confidence: each edge's support (saturating at 20 points) times how far each count stays
// below its limit.
Validation ValidateCandidate(const DoorCandidate& candidate, const OpeningCounts& counts,
                             float min_width, const DoorOptions& options);

}  // namespace autochair::nav::doors
