#include "nav/doors/door_detector.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "nav/doors/cloud_prep.h"
#include "nav/doors/door_candidate.h"
#include "nav/doors/door_selection.h"
#include "nav/doors/door_validation.h"
#include "nav/doors/double_plane.h"
#include "nav/doors/facing_leaves.h"
#include "nav/doors/single_plane.h"
#include "nav/doors/wall_clusters.h"
#include "nav/doors/wall_extraction.h"

namespace autochair::nav::doors {
namespace {

Door ToDoor(const DoorCandidate& c, float confidence) {
  Door d;
  d.left = c.line.PointAt(c.t_left);
  d.right = c.line.PointAt(c.t_right);
  d.centre = 0.5f * (d.left + d.right);
  d.width_m = c.width();
  d.normal = c.line.normal;
  d.axis = PassageAxis(c);
  d.passage_width_m = PassageWidth(c);
  d.kind = c.kind;
  d.confidence = confidence;
  d.points_used = c.points_used;
  return d;
}

// Whether `line` is parallel to an earlier wall and within min_wall_separation of it: the
// wall's depth (a jamb's side faces line up into a plane just behind the face).
bool WithinEarlierWall(const WallLine& line, const std::vector<WallView>& walls,
                       const DoorOptions& options) {
  const auto max_sine =
      static_cast<float>(std::sin(options.parallel_tolerance_deg * std::numbers::pi / 180.0));
  for (const WallView& wall : walls) {
    const Eigen::Vector2f n = wall.line.normal;
    if (std::abs(n.x() * line.normal.y() - n.y() * line.normal.x()) > max_sine) continue;
    if (std::abs(wall.line.Across(line.PointAt(0.0f))) < options.min_wall_separation) return true;
  }
  return false;
}

// The most door-like rejected candidate, for the failure's reason.
struct Rejection {
  Verdict verdict = Verdict::kOccluded;
  DoorCandidate candidate;
  OpeningCounts counts;
  float confidence = -1.0f;
};

// v with `digits` decimals, for messages.
std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

Status RejectionStatus(const Rejection& r, float min_width, const DoorOptions& options) {
  const std::string width = Fixed(r.candidate.width(), 2) + " m";
  switch (r.verdict) {
    case Verdict::kTooNarrow:
      return Status::Error("too_narrow", "the opening is " + width + " wide, the chair needs " +
                                             Fixed(min_width, 2) + " m");
    case Verdict::kLowHeader:
      return Status::Error("low_header", std::to_string(r.counts.header) + " points over the " +
                                             width + " opening are lower than " +
                                             Fixed(options.min_header_height, 2) + " m");
    case Verdict::kBlocked:
      return Status::Error(
          "blocked", std::to_string(r.counts.stray) + " points stand in the " + width + " opening");
    default:
      return Status::Error("no_door", "walls were found but no opening in them is a door");
  }
}

}  // namespace

DoorDetector::DoorDetector(DoorOptions options, const ChairModel& chair)
    : options_(options),
      min_width_(static_cast<float>(chair.width + options.width_margin)),
      status_(options.Validate()) {
  if (status_.ok() && min_width_ > options_.max_width) {
    status_ = Status::Error("invalid_config", "max_width is below the chair's width plus margin");
  }
}

Result<std::vector<Door>> DoorDetector::Detect(const perception::LabeledCloud& cloud,
                                               const DetectRequest& request) const {
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size() && i < cloud.labels.size(); ++i) {
    const perception::PointLabel label = cloud.labels[i];
    if (label == perception::PointLabel::kObstacle || label == perception::PointLabel::kIgnored) {
      points.push_back(cloud.points[i]);
    }
  }
  return Detect(points, request);
}

Result<std::vector<Door>> DoorDetector::Detect(std::span<const Eigen::Vector3f> points,
                                               const DetectRequest& request) const {
  if (!status_.ok()) return status_;
  const PreparedCloud cloud = PrepareCloud(points, request, options_);
  if (static_cast<int>(cloud.coarse.size()) < options_.min_remaining_points) {
    return Status::Error("too_few_points", std::to_string(cloud.coarse.size()) +
                                               " usable points, the detector needs " +
                                               std::to_string(options_.min_remaining_points));
  }

  std::vector<Eigen::Vector3f> remaining = cloud.coarse;
  std::vector<WallView> walls;
  std::vector<Door> doors;
  Rejection best;
  for (int k = 0; k < options_.max_walls; ++k) {
    if (static_cast<int>(remaining.size()) < options_.min_remaining_points) break;
    const std::optional<WallFit> fit =
        FindWall(remaining, request.viewpoint, options_, static_cast<unsigned>(options_.seed + k));
    if (!fit) break;
    if (WithinEarlierWall(fit->line, walls, options_)) {
      remaining = RemoveIndices(remaining, fit->inliers);
      continue;
    }
    const auto behind = static_cast<float>(options_.ransac_distance);
    WallView view = MakeWallView(
        fit->line, WallBand(remaining, fit->line, behind, options_),
        WallBand(cloud.full, fit->line, static_cast<float>(options_.edge_max_behind), options_),
        options_);
    std::vector<DoorCandidate> candidates = SinglePlaneCandidates(view, options_);
    for (const WallView& earlier : walls) {
      for (const DoorCandidate& c : DoublePlaneCandidates(view, earlier, options_)) {
        candidates.push_back(c);
      }
      for (const DoorCandidate& c :
           FacingLeavesCandidates(view, earlier, request.viewpoint, options_)) {
        candidates.push_back(c);
      }
    }
    for (const DoorCandidate& c : candidates) {
      const OpeningCounts counts = CountOpening(c, cloud.full, request.viewpoint, options_);
      const Validation v = ValidateCandidate(c, counts, min_width_, options_);
      if (v.verdict == Verdict::kDoor) {
        doors.push_back(ToDoor(c, v.confidence));
      } else if (v.verdict > best.verdict ||
                 (v.verdict == best.verdict && v.confidence > best.confidence)) {
        best = {v.verdict, c, counts, v.confidence};
      }
    }
    walls.push_back(std::move(view));
    remaining = RemoveIndices(remaining, fit->inliers);
  }

  if (!doors.empty()) return MergeDoors(std::move(doors), request.viewpoint);
  if (walls.empty()) return Status::Error("no_wall", "no vertical plane in the cloud");
  return RejectionStatus(best, min_width_, options_);
}

}  // namespace autochair::nav::doors
