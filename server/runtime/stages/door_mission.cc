#include "server/runtime/stages/door_mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "nav/core/angle.h"
#include "nav/costmap/footprint.h"
#include "nav/doors/door_selection.h"

namespace autochair::server {
namespace {

// The chair counts as passing once its centre is this near the opening's line, m.
constexpr double kPassingAlong = 0.3;
// The camera's view in the scan, either side of ahead, rad (70 degrees wide).
constexpr double kViewRad = 0.61;
// A view mostly (over kOpenFraction of it) clear as far as the scan reaches looks through an
// opening (a wall even 3 m away is not clear).
constexpr double kOpenFraction = 0.6;
// Kept clear around the circle a turn on the spot sweeps, m.
constexpr double kTurnMarginM = 0.05;
// A look to one side ends this near its heading, rad.
constexpr double kSweepDoneRad = 0.05;
// Beyond an accepted detection's width gate, a narrower opening than the chair plus this is
// refused, m.
constexpr double kWidthMargin = 0.05;

std::string Metres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m", m);
  return text;
}

}  // namespace

DoorMission::DoorMission(const DoorMissionOptions& options, const nav::ChairModel& chair)
    : options_(options), chair_(chair), detector_(options.detector, chair) {}

void DoorMission::Start(nav::Time now) {
  phase_ = Phase::kSearching;
  started_ = now;
  last_detect_.reset();
  estimate_.Clear();
  too_narrow_.clear();
  search_start_.reset();
  ahead_m_ = std::numeric_limits<double>::infinity();
  backing_ = false;
  backed_up_ = false;
  sweep_yaw_.reset();
  sweep_step_ = 0;
  passing_reported_ = false;
  status_ = DoorStatus{};
  status_.phase = "searching";
}

void DoorMission::Stop() {
  if (!active()) return;
  phase_ = Phase::kDone;
  status_.phase = "cancelled";
}

void DoorMission::OnFrame(const nav::perception::PerceptionFrame& frame,
                          const nav::Pose2& map_T_base) {
  if (!active()) return;
  // How near the wall ahead is: the nearest obstacle in the camera's view, or 0 when most of
  // the view looks through an opening (a wide door seen from 1 m fills it).
  ahead_m_ = std::numeric_limits<double>::infinity();
  int seen = 0, open = 0;
  const nav::perception::LaserScan& scan = frame.scan;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double angle = std::remainder(scan.angle_min + i * scan.angle_increment, 2 * M_PI);
    const float r = scan.ranges[i];
    if (std::abs(angle) > kViewRad || std::isnan(r)) continue;
    ++seen;
    if (std::isinf(r)) ++open;  // clear as far as the scan reaches
    if (std::isfinite(r)) ahead_m_ = std::min(ahead_m_, static_cast<double>(r));
  }
  if (seen > 0 && open > kOpenFraction * seen) ahead_m_ = 0.0;
  if (last_detect_ &&
      nav::ToSeconds(frame.stamp - *last_detect_) < 1.0 / options_.detect_hz - 1e-6) {
    return;
  }
  nav::doors::DetectRequest request;
  if (estimate_.valid()) {
    // Near the frame the camera sees too little of the wall to measure it again.
    const double along = (estimate_.centre() - map_T_base.translation()).dot(axis_);
    if (along < options_.redetect_until_m) return;
    // Walls beyond the door are not it: cut the cloud just past the opening's line.
    const double c = std::cos(map_T_base.yaw()), sn = std::sin(map_T_base.yaw());
    const Eigen::Vector2d axis_base(c * axis_.x() + sn * axis_.y(),
                                    -sn * axis_.x() + c * axis_.y());
    request.cut = nav::doors::ApproachCut{Eigen::Vector2f::Zero(), axis_base.cast<float>(),
                                          static_cast<float>(along + 0.5)};
  }
  last_detect_ = frame.stamp;
  const auto t0 = std::chrono::steady_clock::now();
  auto found = detector_.Detect(frame.cloud, request);
  status_.last_detect_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  status_.detect_ms.push_back(status_.last_detect_ms);
  if (!found.ok()) {
    if (found.status().code() == "too_narrow") too_narrow_ = found.status().message();
    return;
  }
  std::vector<nav::doors::Door> doors = std::move(found).value();
  if (!estimate_.valid()) {
    auto ahead = nav::doors::PickDoor(doors, Eigen::Vector2f::Zero(), 0.0f,
                                      static_cast<float>(options_.max_bearing_rad));
    if (!ahead.ok() || ahead->centre.norm() > options_.max_range_m ||
        ahead->confidence < options_.min_confidence) {
      return;
    }
    doors = {*ahead};
  }
  for (const nav::doors::Door& d : doors) {
    nav::doors::DoorSighting s;
    s.left = map_T_base * d.left.cast<double>();
    s.right = map_T_base * d.right.cast<double>();
    s.confidence = d.confidence;
    s.stamp = frame.stamp;
    s.axis = Eigen::Rotation2Dd(map_T_base.yaw()) * d.axis.cast<double>();
    s.passage_width = d.passage_width_m;
    const bool first = !estimate_.valid();
    if (!estimate_.Add(s)) continue;
    if (first) {
      axis_ = estimate_.AxisFrom(map_T_base.translation());
      status_.first_distance_m = d.centre.cast<double>().norm();
    } else {
      // Nearer sightings refine the way through too; its sense stays the first one's, so the
      // chair keeps going the way it started even once it is past the opening.
      const Eigen::Vector2d refined = estimate_.AxisFrom(map_T_base.translation());
      axis_ = refined.dot(axis_) >= 0 ? refined : Eigen::Vector2d(-refined);
    }
    break;
  }
  if (estimate_.valid()) {
    status_.found = true;
    status_.left = estimate_.left();
    status_.right = estimate_.right();
    status_.width_m = estimate_.width();
    status_.confidence = estimate_.confidence();
    status_.sightings = estimate_.sightings();
  }
}

double DoorMission::SweepRate(const nav::Pose2& pose) {
  // A door beside the heading (a start 30 degrees off) has an edge outside the camera's view:
  // look left, then right, then back, each turn_rate slowly enough for the detector to see.
  const double targets[] = {options_.sweep_rad, -options_.sweep_rad, 0.0};
  if (!sweep_yaw_) sweep_yaw_ = pose.yaw();
  while (sweep_step_ < 3) {
    const double error = nav::NormalizeAngle(*sweep_yaw_ + targets[sweep_step_] - pose.yaw());
    if (std::abs(error) > kSweepDoneRad) return std::copysign(options_.sweep_speed, error);
    ++sweep_step_;
  }
  return 0.0;
}

void DoorMission::Fail(Step& step, nav::Time now, const std::string& code,
                       const std::string& message) {
  phase_ = Phase::kDone;
  status_.phase = "failed";
  status_.failure = code;
  step.cancel = true;
  step.events.push_back({now, nav::executive::MissionState::kFailed, code, message});
}

DoorMission::Step DoorMission::Tick(nav::Time now, const std::optional<nav::Pose2>& pose,
                                    nav::executive::MissionState navigator,
                                    const nav::Status& navigator_failure,
                                    const nav::costmap::Costmap* local) {
  using nav::executive::MissionState;
  Step step;
  if (phase_ == Phase::kSearching) {
    if (pose && !search_start_) search_start_ = *pose;
    if (!estimate_.valid() && pose && search_start_ &&
        nav::ToSeconds(now - started_) > options_.look_s) {
      // Back up slowly (straight, through the safety gate), only while too near the wall ahead
      // and at most back_up_m, then stand.
      const double backed = (search_start_->translation() - pose->translation()).norm();
      if (!backing_ && !backed_up_ && ahead_m_ < options_.back_up_within_m) backing_ = true;
      if (backing_ && (backed >= options_.back_up_m || ahead_m_ >= options_.back_up_until_m)) {
        backing_ = false;
        backed_up_ = true;  // once per mission
      }
      step.twist = nav::Twist{backing_ ? -options_.back_up_speed : 0.0, 0.0};
      // Looking to the sides turns on the spot, where the camera does not look: only where the
      // whole circle it sweeps is known free (the map, or what was seen on the way there).
      if (!backing_ && local != nullptr && CanTurnAt(*local, pose->translation(), true)) {
        step.twist->angular = SweepRate(*pose);
      }
    }
    if (estimate_.valid() && pose) {
      const double ahead = (estimate_.centre() - pose->translation()).dot(axis_);
      step.events.push_back({now, navigator, "door_found",
                             "Door found: " + Metres(estimate_.width()) + " wide, " +
                                 Metres(ahead) + " ahead (confidence " +
                                 std::to_string(estimate_.confidence()).substr(0, 4) + ")."});
      if (estimate_.passage_width() < chair_.width + kWidthMargin) {
        Fail(step, now, "door_too_narrow",
             "The door leaves " + Metres(estimate_.passage_width()) +
                 " to pass: too narrow for this chair (" + Metres(chair_.width) + ").");
        return step;
      }
      const std::vector<nav::Pose2> path = Path(*pose);
      step.start = nav::executive::NavGoal{path.back(), "through the door"};
      phase_ = Phase::kDriving;
      status_.phase = "aligning";
      step.events.push_back(
          {now, navigator, "door_aligning", "Lining up with the door to go straight through."});
    } else if (nav::ToSeconds(now - started_) > options_.search_s +
                                                    options_.back_up_m / options_.back_up_speed +
                                                    4 * options_.sweep_rad / options_.sweep_speed) {
      step.twist = nav::Twist{};
      if (!too_narrow_.empty()) {
        Fail(step, now, "door_too_narrow", "The opening ahead is too narrow for this chair.");
      } else {
        Fail(step, now, "door_lost", "No door found ahead. Face the door and try again.");
      }
    }
    return step;
  }
  if (phase_ != Phase::kDriving) return step;
  if (pose && !passing_reported_ &&
      (pose->translation() - estimate_.centre()).dot(axis_) > -kPassingAlong) {
    passing_reported_ = true;
    status_.phase = "passing";
    step.events.push_back({now, navigator, "door_passing", "Going through the door."});
  }
  if (navigator == MissionState::kArrived) {
    phase_ = Phase::kDone;
    status_.phase = "passed";
    step.events.push_back({now, navigator, "door_passed", "Through the door."});
  } else if (navigator == MissionState::kFailed) {
    Fail(step, now, "door_blocked",
         "Could not get through the door: " + navigator_failure.message());
  } else if (navigator == MissionState::kCancelled || navigator == MissionState::kStopped) {
    phase_ = Phase::kDone;
    status_.phase = "cancelled";
  }
  return step;
}

void DoorMission::ClearEdgeNoise(nav::costmap::Costmap& map) const {
  if (!estimate_.valid()) return;
  const Eigen::Vector2d l = estimate_.left(), r = estimate_.right();
  const double width = (r - l).norm();
  const Eigen::Vector2d along = (r - l) / std::max(width, 1e-9);
  const Eigen::Vector2d normal(-along.y(), along.x());
  const double reach = options_.edge_band_m + options_.edge_depth_m;
  for (const Eigen::Vector2d& edge : {l, r}) {
    const auto lo = map.WorldToCellUnchecked(edge - Eigen::Vector2d(reach, reach));
    const auto hi = map.WorldToCellUnchecked(edge + Eigen::Vector2d(reach, reach));
    for (int y = lo.y; y <= hi.y; ++y) {
      for (int x = lo.x; x <= hi.x; ++x) {
        const nav::CellIndex c{x, y};
        if (!map.Contains(c) || map.at(c) != nav::costmap::kLethalCost) continue;
        const Eigen::Vector2d v = map.CellCenter(c) - l;
        const double t = v.dot(along);  // along the opening from the left edge, m
        const double inside = std::min(t, width - t);
        if (inside <= 0 || inside > options_.edge_band_m) continue;
        if (std::abs(v.dot(normal)) > options_.edge_depth_m) continue;
        map.at(c) = nav::costmap::kFreeCost;
      }
    }
  }
}

bool DoorMission::CanTurnAt(const nav::costmap::Costmap& local, const Eigen::Vector2d& at,
                            bool unknown_blocks) const {
  // Turning on the spot sweeps the circle through the footprint's corners: nothing seen in it,
  // and with `unknown_blocks` nothing unseen either.
  const double radius =
      nav::costmap::Footprint::FromChair(chair_).CircumscribedRadius() + kTurnMarginM;
  const Eigen::Vector2d r(radius, radius);
  const nav::CellIndex lo = local.WorldToCellUnchecked(at - r);
  const nav::CellIndex hi = local.WorldToCellUnchecked(at + r);
  for (int y = lo.y; y <= hi.y; ++y) {
    for (int x = lo.x; x <= hi.x; ++x) {
      const nav::CellIndex c{x, y};
      const nav::costmap::Cost cost = local.ValueOr(c);
      const bool blocks = cost == nav::costmap::kLethalCost ||
                          (unknown_blocks && cost == nav::costmap::kNoInformation);
      if (blocks && (local.CellCenter(c) - at).norm() <= radius) return false;
    }
  }
  return true;
}

std::vector<nav::Pose2> DoorMission::Path(const nav::Pose2& start,
                                          const nav::costmap::Costmap* local) const {
  const Eigen::Vector2d along = estimate_.right() - estimate_.left();
  std::function<bool(const Eigen::Vector2d&)> can_turn;
  if (local != nullptr) {
    // What was never seen counts as free for a run start ahead (the controller checks the turn
    // again when it gets there, with what it has seen by then).
    can_turn = [this, local](const Eigen::Vector2d& at) { return CanTurnAt(*local, at, false); };
  }
  return nav::doors::DoorPath(start, estimate_.centre(), axis_, options_.path,
                              Eigen::Vector2d(-along.y(), along.x()), can_turn);
}

}  // namespace autochair::server
