#pragma once

#include <optional>
#include <string>
#include <vector>

#include "nav/core/chair_model.h"
#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/core/twist.h"
#include "nav/costmap/costmap.h"
#include "nav/doors/door_detector.h"
#include "nav/doors/door_estimate.h"
#include "nav/doors/door_path.h"
#include "nav/executive/navigator.h"
#include "nav/perception/perception_types.h"

namespace autochair::server {

// "Go through the door ahead": find the door in the camera's 3D obstacles (no map needed),
// then drive straight and centred through it and stop beyond, re-detecting while the door is
// still far enough to see whole.
struct DoorMissionOptions {
  nav::doors::DoorOptions detector;
  nav::doors::DoorPathOptions path;
  double search_s = 7.0;     // looking for a door this long, besides backing up and looking to the
                             // sides, before giving up, s
  double detect_hz = 5.0;    // detections per second while looking and approaching, Hz
  double max_range_m = 4.0;  // doors farther than this are not "ahead", m
  double max_bearing_rad = 0.9;  // ... nor ones this far off the chair's heading, rad
  // A first sighting with less confidence (edges barely supported, points in the opening) is
  // more often something else (a leaf and the far jamb) than the door: it does not start one.
  double min_confidence = 0.2;
  double redetect_until_m = 1.2;  // re-detect until the chair is this near the opening's line, m
  // Too near to see the frame whole (at 1 m a 0.9 m door fills the camera's view): after
  // look_s without a door the chair backs up slowly, at most back_up_m, and looks again. The
  // camera (70 degrees wide, 0.3 m ahead of the axle) sees the widest door (detector.max_width,
  // 2 m) with wall beside both edges from about 2.2 m: from a 1 m start that is 1.2 m back.
  // Backing up is blind (the camera looks forward, and without a map nothing behind the chair
  // is known), so it is only for that case: the chair backs up only when the wall ahead (the
  // nearest obstacle in view, or an opening filling most of the view) is nearer than
  // back_up_within_m, and stops once it is back_up_until_m away.
  double look_s = 1.2;
  double back_up_m = 1.2;
  double back_up_speed = 0.15;    // m/s
  double back_up_within_m = 1.6;  // wall ahead nearer than this: too near to see the door, m
  double back_up_until_m = 2.2;   // ... backing up stops once it is this far, m
  // Then, still without a door, it turns in place to look sweep_rad to the left and to the
  // right of where it faced (the camera sees 35 degrees either side), where the circle the
  // turn sweeps is known free (from the map or seen before).
  double sweep_rad = 0.6;
  double sweep_speed = 0.35;  // rad/s
  // Off by default: clearing the frame's edge noise gets the chair through doors it otherwise
  // stops at, but with a leaf beside the frame (the doors bench's D05) it let the chair touch
  // it. Until that is understood, a traversal stops short rather than risk contact.
  double edge_band_m = 0.0;   // frame noise cleared this far into the opening, m
  double edge_depth_m = 0.2;  // ... this far either side of the opening's line, m

  template <class V>
  void VisitFields(V& v) {
    v.Section("detector", detector, "the door detector's thresholds");
    v.Section("path", path, "the straight runs through the door");
    v.Field("search_s", search_s,
            "time spent looking for a door, besides backing up, before giving up, s",
            nav::Range{0.5, 60});
    v.Field("detect_hz", detect_hz, "detections per second during a traversal, Hz",
            nav::Range{0.5, 30});
    v.Field("max_range_m", max_range_m, "farthest door taken as ahead, m", nav::Range{0.5, 10});
    v.Field("min_confidence", min_confidence, "least confidence of the first sighting, 0..1",
            nav::Range{0, 1});
    v.Field("max_bearing_rad", max_bearing_rad, "largest bearing of a door ahead, rad",
            nav::Range{0.1, 3.2});
    v.Field("redetect_until_m", redetect_until_m,
            "re-detect until the chair is this near the opening, m", nav::Range{0, 5});
    v.Field("look_s", look_s, "looking before backing up to see the door whole, s",
            nav::Range{0.1, 30});
    v.Field("back_up_m", back_up_m, "farthest the chair backs up to see the door, m (0: never)",
            nav::Range{0, 3});
    v.Field("back_up_within_m", back_up_within_m,
            "back up to see the door only when the wall ahead is nearer than this, m",
            nav::Range{0, 10});
    v.Field("back_up_until_m", back_up_until_m, "... and stop once it is this far, m",
            nav::Range{0, 10});
    v.Field("sweep_rad", sweep_rad, "looking this far to either side for a door, rad (0: never)",
            nav::Range{0, 1.5});
    v.Field("sweep_speed", sweep_speed, "turn rate while looking to the sides, rad/s",
            nav::Range{0.05, 1.0});
    v.Field("back_up_speed", back_up_speed, "backing-up speed while looking, m/s",
            nav::Range{0.05, 0.5});
    v.Field("edge_band_m", edge_band_m, "frame noise cleared this far into the opening, m",
            nav::Range{0, 0.2});
    v.Field("edge_depth_m", edge_depth_m, "... and this far either side of its line, m",
            nav::Range{0, 0.5});
  }
};

// What the UI and the benchmark see of a traversal.
struct DoorStatus {
  std::string phase = "idle";  // idle, searching, aligning, passing, passed, failed
  bool found = false;
  Eigen::Vector2d left = Eigen::Vector2d::Zero(), right = Eigen::Vector2d::Zero();  // map frame
  double width_m = 0.0;
  double confidence = 0.0;
  int sightings = 0;
  double first_distance_m = 0.0;  // from the chair to the opening at the first sighting, m
  double last_detect_ms = 0.0;    // wall time of the newest detection, ms
  std::vector<double> detect_ms;  // every detection's wall time this mission, ms
  std::string failure;            // code when failed
};

class DoorMission {
 public:
  DoorMission(const DoorMissionOptions& options, const nav::ChairModel& chair);

  void Start(nav::Time now);
  // Ends it without a verdict (a new goal, cancel, e-stop).
  void Stop();
  bool active() const { return phase_ != Phase::kIdle && phase_ != Phase::kDone; }
  bool has_door() const { return estimate_.valid(); }

  // A perception frame and the chair's map pose when it was taken.
  void OnFrame(const nav::perception::PerceptionFrame& frame, const nav::Pose2& map_T_base);

  // Once per tick. `navigator` is the mission's state after the navigator's step.
  struct Step {
    std::optional<nav::executive::NavGoal> start;  // start the navigator to this goal
    bool cancel = false;                           // cancel the navigator (failed)
    std::vector<nav::executive::NavigatorEvent> events;
    // While looking, the drive request in place of the navigator's (backing up to see more).
    std::optional<nav::Twist> twist;
  };
  // `local`, the local costmap, says where the chair may turn on the spot to look for the door.
  Step Tick(nav::Time now, const std::optional<nav::Pose2>& pose,
            nav::executive::MissionState navigator, const nav::Status& navigator_failure,
            const nav::costmap::Costmap* local = nullptr);

  // True when ClearEdgeNoise changes anything (a door is measured and edge_band_m > 0).
  bool clears_edge_noise() const { return has_door() && options_.edge_band_m > 0; }
  // Frees the lethal cells inside the measured opening within edge_band_m of its edges and
  // edge_depth_m of its line: depth noise and flying pixels at the frame, which the detector's
  // fit averages out but a costmap keeps. The middle of the opening is left as seen.
  void ClearEdgeNoise(nav::costmap::Costmap& map) const;

  // The path from `start` through the door (the planner's while the mission drives).
  // With `local` (the local costmap), the run starts where the chair can turn onto it.
  std::vector<nav::Pose2> Path(const nav::Pose2& start,
                               const nav::costmap::Costmap* local = nullptr) const;
  const DoorStatus& status() const { return status_; }

 private:
  enum class Phase { kIdle, kSearching, kDriving, kDone };
  void Fail(Step& step, nav::Time now, const std::string& code, const std::string& message);
  // Whether turning on the spot at `at` keeps clear of everything seen in `local` (and, with
  // `unknown_blocks`, of everything not seen).
  bool CanTurnAt(const nav::costmap::Costmap& local, const Eigen::Vector2d& at,
                 bool unknown_blocks) const;
  // The turn rate of the sideways looks at `pose`, rad/s; 0 once they are done.
  double SweepRate(const nav::Pose2& pose);

  DoorMissionOptions options_;
  nav::ChairModel chair_;
  nav::doors::DoorDetector detector_;
  nav::doors::DoorEstimate estimate_;
  Phase phase_ = Phase::kIdle;
  nav::Time started_{};
  std::optional<nav::Time> last_detect_;
  std::optional<nav::Pose2> search_start_;  // where the chair was when it began to look
  double ahead_m_ = 0.0;    // nearest obstacle straight ahead in the newest frame's scan, m
  bool backing_ = false;    // backing up to see the door whole
  bool backed_up_ = false;  // ... done: it backs up once per mission
  std::optional<double> sweep_yaw_;  // the heading the sideways looks are relative to, rad
  int sweep_step_ = 0;               // 0 left, 1 right, 2 back, 3 done
  Eigen::Vector2d axis_ = Eigen::Vector2d::UnitX();  // the way through, fixed at the first sighting
  std::string too_narrow_;  // the detector's message when the only openings were too narrow
  bool passing_reported_ = false;
  DoorStatus status_;
};

}  // namespace autochair::server
