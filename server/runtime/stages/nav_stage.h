#pragma once

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "nav/core/chair_model.h"
#include "nav/core/grid.h"
#include "nav/costmap/costmap_stack.h"
#include "nav/costmap/inflation.h"
#include "nav/executive/navigator.h"
#include "nav/perception/obstacle_tracker.h"
#include "nav/planning/global_planner.h"
#include "nav/planning/local_controller.h"
#include "nav/planning/route_planner.h"
#include "server/runtime/nav_options.h"
#include "server/runtime/pose_history.h"
#include "server/runtime/stage.h"
#include "server/runtime/stages/door_mission.h"

namespace autochair::server {

// A place the rider can ask for by name.
struct Destination {
  std::string name;
  nav::Pose2 pose;
};

// The map the stack navigates on, with its named places.
struct NavMap {
  nav::Grid grid;
  std::uint64_t version = 1;
  std::vector<Destination> destinations;
};

// Navigation, once per control tick: perception into the costmaps, the navigator (global
// planner and local controller), then the safety gate, whose verdict becomes cmd_vel. The gate
// runs every tick, with or without a mission, and there is no way around it.
class NavStage final : public Stage {
 public:
  NavStage(const NavOptions& options, const nav::ChairModel& chair, std::optional<NavMap> map);
  ~NavStage() override;
  std::string_view name() const override { return "nav"; }
  void OnCommand(const Command& command, RuntimeState& state) override;
  void Step(const TickContext& tick, RuntimeState& state) override;

  // Replaces the map (a corrected floor plan): running missions replan on it.
  void SetMap(NavMap map);

 private:
  class Planner;
  class Follower;

  void FeedPerception(RuntimeState& state);
  std::optional<nav::Pose2> PoseAt(nav::Time stamp) const;
  // Distance from p to the map's nearest obstacle, m (large without a map or far away).
  double MapDistance(const Eigen::Vector2d& p) const;
  void Publish(const TickContext& tick, RuntimeState& state);

  NavOptions options_;
  nav::ChairModel chair_;
  nav::costmap::Footprint footprint_;
  std::optional<NavMap> map_;
  nav::perception::ObstacleTracker tracker_;  // people walking, from the local points
  nav::costmap::DistanceField map_field_;     // distances to the map's obstacles (bounded)
  nav::costmap::Costmap static_inflated_;     // the map alone, inflated: is a goal in its walls?
  nav::costmap::CostmapStack global_;
  nav::costmap::CostmapStack local_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<Follower> follower_;
  nav::executive::Navigator navigator_;
  DoorMission door_;                    // "go through the door ahead"
  nav::costmap::Costmap door_costmap_;  // the local costmap with the door frame's noise cleared

  std::shared_ptr<const nav::perception::PerceptionFrame> last_perception_;
  std::optional<nav::Pose2> scan_pose_;  // the chair's map pose when last_perception_ was taken
  std::shared_ptr<const std::vector<Eigen::Vector2d>> obstacle_points_;  // for telemetry
  std::shared_ptr<const nav::perception::Cells2D> last_memory_;
  PoseHistory pose_history_;          // map_T_base by odometry stamp
  std::uint64_t global_version_ = 0;  // bumps when the global costmap changed
  std::uint64_t zones_version_ = 0;   // bumps when the zones change
  std::shared_ptr<const nav::costmap::Costmap> global_snapshot_;
  std::deque<nav::executive::NavigatorEvent> events_;
  std::int64_t events_total_ = 0;
};

}  // namespace autochair::server
