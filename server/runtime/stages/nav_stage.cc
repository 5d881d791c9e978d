#include "server/runtime/stages/nav_stage.h"

#include <chrono>

#include "nav/core/angle.h"
#include "nav/core/log.h"
#include "nav/executive/safety_gate.h"
#include "nav/perception/laser_scan.h"

namespace autochair::server {
namespace {

constexpr std::size_t kMaxEvents = 32;     // kept for the UI
constexpr double kPoseHistoryS = 2.0;      // map poses kept to place older frames, s
constexpr double kPoseExtrapolateS = 0.2;  // a frame this much newer than the pose still fits, s
// Obstacle points this close to a wall of the map are that wall, seen with depth noise, mixed
// depths at its edges and a little pose error: the map already holds it, and a second, noisier
// copy would narrow doors. The planner's costmap attributes more to the map than the local one
// the controller and the safety gate drive on.
constexpr double kSameAsMapLocalM = 0.15;
constexpr double kSameAsMapGlobalM = 0.22;
// A remembered obstacle cell is dropped when the live scan reaches this far beyond it, m.
constexpr double kSeenFreeMarginM = 0.3;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// The global planner on the global costmap, as the navigator sees it.
class NavStage::Planner final : public nav::executive::PlannerPort {
 public:
  Planner(const nav::planning::GlobalPlannerOptions& options,
          const nav::planning::LaneOptions& lane, const nav::planning::PassageOptions& passage,
          const nav::costmap::Footprint& footprint, const nav::costmap::CostmapStack& global)
      : planner_(options, lane, passage, footprint, global.inflation()),
        footprint_(footprint),
        global_(global) {}

  nav::executive::PlanOutcome Plan(const nav::Pose2& start, const nav::Pose2& goal) override {
    // Through a door: the straight runs the door mission measured, map or no map.
    if (door && door->active() && door->has_door()) {
      ++plans;
      return {nav::Status::Ok(), door->Path(start, local), false};
    }
    if (!has_map) {
      return {nav::Status::Error("no_map", "No map is loaded, so there is no route to plan"),
              {},
              false};
    }
    const auto t0 = std::chrono::steady_clock::now();
    nav::planning::PlanResult result = planner_.Plan(global_.costmap(), start, goal);
    // A goal the map leaves free but something seen there covers (a person, a trolley) is
    // waited for; a goal in the map's walls is not.
    const bool live_only = result.status.code() == nav::planning::kGoalOccupied && static_map &&
                           !nav::costmap::FootprintInCollision(*static_map, goal, footprint_);
    plan_ms = MsSince(t0);
    ++plans;
    return {result.status, std::move(result.path.poses), live_only};
  }

  bool has_map = false;
  const nav::costmap::Costmap* static_map = nullptr;  // the map alone, inflated
  const DoorMission* door = nullptr;                  // plans through its door while it drives
  const nav::costmap::Costmap* local = nullptr;       // this tick's local costmap, for the door
  double plan_ms = 0.0;
  std::int64_t plans = 0;

 private:
  nav::planning::RoutePlanner planner_;
  nav::costmap::Footprint footprint_;
  const nav::costmap::CostmapStack& global_;
};

// The local controller on the rolling costmap, as the navigator sees it.
class NavStage::Follower final : public nav::executive::FollowerPort {
 public:
  Follower(const nav::planning::LocalControllerOptions& options,
           const nav::costmap::Footprint& footprint, const nav::costmap::CostmapStack& local)
      : controller_(options, footprint), local_(local) {}

  void SetPath(const std::vector<nav::Pose2>& path) override { controller_.SetPath(path); }
  void Reset() override { controller_.Reset(); }
  nav::executive::FollowOutcome Follow(const nav::Pose2& map_T_base, const nav::Twist& velocity,
                                       nav::Time now) override {
    nav::planning::ControlInput in;
    in.now = now;
    in.map_T_base = map_T_base;
    in.pose_stamp = pose_stamp;
    in.velocity = velocity;
    in.local_costmap = costmap ? costmap : &local_.costmap();
    in.moving = moving;
    const auto t0 = std::chrono::steady_clock::now();
    last = controller_.Step(in);
    control_ms = MsSince(t0);
    switch (last.status) {
      case nav::planning::ControlStatus::kFollowing:
        return {last.command, nav::executive::FollowStatus::kFollowing};
      case nav::planning::ControlStatus::kArrived:
        return {{}, nav::executive::FollowStatus::kArrived};
      case nav::planning::ControlStatus::kYielding:
        return {last.command, nav::executive::FollowStatus::kYielding};
      case nav::planning::ControlStatus::kBlocked:
      case nav::planning::ControlStatus::kNoPath:
        break;
    }
    return {{}, nav::executive::FollowStatus::kBlocked};
  }
  void RecordSent(const nav::Twist& sent) { controller_.RecordSent(sent); }

  std::optional<nav::Time> pose_stamp;
  std::vector<nav::MovingObstacle> moving;         // the tracker's, this tick
  const nav::costmap::Costmap* costmap = nullptr;  // this tick's (null: the local stack's)
  nav::planning::ControlOutput last;
  double control_ms = 0.0;

 private:
  nav::planning::LocalController controller_;
  const nav::costmap::CostmapStack& local_;
};

NavStage::NavStage(const NavOptions& options, const nav::ChairModel& chair,
                   std::optional<NavMap> map)
    : options_(options),
      chair_(chair),
      footprint_(nav::costmap::Footprint::FromChair(chair)),
      tracker_(options.tracker),
      global_(nav::costmap::CostmapStack::Global(options.costmap, footprint_)),
      local_(nav::costmap::CostmapStack::Local(options.costmap, footprint_)),
      planner_(std::make_unique<Planner>(options.planner, options.lane, options.passage, footprint_,
                                         global_)),
      follower_(std::make_unique<Follower>(options.controller, footprint_, local_)),
      navigator_(options.navigator, *planner_, *follower_),
      door_(options.door, chair),
      pose_history_(kPoseHistoryS, kPoseExtrapolateS) {
  planner_->door = &door_;
  if (map) SetMap(std::move(*map));
}

NavStage::~NavStage() = default;

void NavStage::SetMap(NavMap map) {
  const nav::costmap::Costmap walls = nav::costmap::CostmapFromGrid(map.grid);
  map_field_ = nav::costmap::ComputeDistanceField(walls, 2 * kSameAsMapGlobalM);
  global_.SetMap(map.grid, map.version);
  local_.SetMap(map.grid, map.version);
  static_inflated_ = nav::costmap::Inflated(walls, footprint_, options_.costmap.inflation);
  planner_->has_map = true;
  planner_->static_map = &static_inflated_;
  map_ = std::move(map);
  global_version_ = 0;  // forces a global update on the next tick
}

void NavStage::OnCommand(const Command& command, RuntimeState& state) {
  if (std::holds_alternative<DoorCommand>(command)) {
    if (nav::executive::IsActive(navigator_.state())) {
      navigator_.Cancel(state.now, "Going through the door ahead instead.");
    }
    door_.Start(state.now);
    events_.push_back(
        {state.now, navigator_.state(), "door_searching", "Looking for the door ahead."});
    ++events_total_;
    return;
  }
  if (std::holds_alternative<GoalCommand>(command) ||
      std::holds_alternative<CancelCommand>(command)) {
    door_.Stop();
  }
  if (const auto* goal = std::get_if<GoalCommand>(&command)) {
    std::vector<nav::executive::NavGoal> goals;
    for (const GoalSpec& spec : goal->goals) {
      if (spec.pose) {
        goals.push_back({*spec.pose, spec.destination});
        continue;
      }
      const Destination* found = nullptr;
      if (map_) {
        for (const Destination& d : map_->destinations) {
          if (d.name == spec.destination) found = &d;
        }
      }
      if (!found) {
        events_.push_back({state.now, navigator_.state(), "unknown_destination",
                           "There is no destination called \"" + spec.destination + "\"."});
        ++events_total_;
        return;
      }
      goals.push_back({found->pose, found->name});
    }
    if (nav::Status s = navigator_.Start(std::move(goals), state.now); !s.ok()) {
      events_.push_back({state.now, navigator_.state(), s.code(), s.message()});
      ++events_total_;
    }
  } else if (const auto* cancel = std::get_if<CancelCommand>(&command)) {
    navigator_.Cancel(state.now, cancel->reason.empty() ? "Cancelled." : cancel->reason);
  } else if (const auto* set_map = std::get_if<SetMapCommand>(&command)) {
    if (!set_map->grid) return;
    NavMap map;
    map.grid = *set_map->grid;
    map.version = set_map->version;
    if (map_) map.destinations = map_->destinations;
    SetMap(std::move(map));
  } else if (const auto* zones = std::get_if<SetZonesCommand>(&command)) {
    global_.SetZones(zones->zones);
    local_.SetZones(zones->zones);
    ++zones_version_;
  }
}

double NavStage::MapDistance(const Eigen::Vector2d& p) const {
  return map_ ? map_field_.DistanceAt(p, 1e9) : 1e9;
}

std::optional<nav::Pose2> NavStage::PoseAt(nav::Time stamp) const {
  return pose_history_.At(stamp);
}

void NavStage::FeedPerception(RuntimeState& state) {
  if (state.perception && state.perception != last_perception_) {
    last_perception_ = state.perception;
    const nav::perception::PerceptionFrame& frame = *state.perception;
    scan_pose_ = PoseAt(frame.stamp);
    if (const auto pose = scan_pose_) {
      nav::costmap::ObstacleObservation local;
      local.stamp = frame.stamp;
      local.origin = pose->translation();
      local.scan.angle_min = frame.scan.angle_min + pose->yaw();
      local.scan.angle_increment = frame.scan.angle_increment;
      local.scan.range_max = frame.scan.range_max;
      local.scan.ranges = frame.scan.ranges;
      nav::costmap::ObstacleObservation global = local;
      for (const auto& c : frame.obstacle_cells) {
        const Eigen::Vector2d p = *pose * c.cast<double>();
        const double to_map = MapDistance(p);
        if (to_map >= kSameAsMapLocalM) local.points.push_back(p);
        if (to_map >= kSameAsMapGlobalM) global.points.push_back(p);
      }
      for (const auto& c : frame.dropoff_cells) {
        local.points.push_back(*pose * c.cast<double>());
        global.points.push_back(local.points.back());
      }
      if (door_.active()) door_.OnFrame(frame, *pose);
      // Points beside the map's walls are the walls; the rest may be people walking.
      tracker_.Update(frame.stamp, local.points, *pose, frame.scan);
      for (const auto& d : tracker_.TakeVacated()) {
        state.vacated.push_back(d);
        local.vacated.push_back({d.centre, d.radius});
        global.vacated.push_back({d.centre, d.radius});
      }
      obstacle_points_ = std::make_shared<const std::vector<Eigen::Vector2d>>(local.points);
      local_.AddObservation(std::move(local));
      global_.AddObservation(std::move(global));
    }
  }
  if (state.memory_cells && state.memory_cells != last_memory_) {
    last_memory_ = state.memory_cells;
    nav::costmap::ProjectedObstacles local, global;
    local.stamp = global.stamp = state.memory_stamp;
    for (const auto& c : state.memory_cells->centres) {
      const Eigen::Vector2d p = c.cast<double>();  // the memory is in the map frame
      // What the camera sees free right now is free: memory is for what is out of view (and
      // keeps a stray reading from long ago from closing a doorway).
      if (scan_pose_ &&
          nav::perception::ScanSeesPast(last_perception_->scan, *scan_pose_, p, kSeenFreeMarginM)) {
        continue;
      }
      const double to_map = MapDistance(p);
      if (to_map >= kSameAsMapLocalM) local.cells.push_back(p);
      if (to_map >= kSameAsMapGlobalM) global.cells.push_back(p);
    }
    local_.SetProjectedObstacles(std::move(local));
    global_.SetProjectedObstacles(std::move(global));
  }
}

void NavStage::Step(const TickContext& tick, RuntimeState& state) {
  std::optional<nav::Pose2> pose;
  if (state.map_T_base && state.map_T_odom) {
    pose = state.map_T_base->value;
    pose_history_.Add(*state.map_T_base);
  }
  FeedPerception(state);
  if (pose) {
    local_.Update(*pose);
    if (map_ && (tick.map_update || global_version_ == 0)) {
      if (!global_.Update(*pose).empty() || global_version_ == 0) {
        ++global_version_;
        global_snapshot_ = std::make_shared<const nav::costmap::Costmap>(global_.costmap());
      }
    }
  }

  // The navigator's request: zero unless a mission is driving.
  nav::executive::NavigatorInput in;
  in.now = tick.now;
  in.map_T_base = pose;
  if (state.odometry) in.velocity = state.odometry->value.velocity;
  in.estop_latched = state.estop_latched;
  in.map_version = (map_ ? map_->version : 0) * 1000003 + zones_version_;
  follower_->moving = tracker_.Moving();
  // Through a measured door, the edge noise of its frame is not an obstacle (it would close a
  // 0.81 m door to less than the chair): the controller and the gate see the corrected copy.
  const nav::costmap::Costmap* local_map = &local_.costmap();
  if (door_.active() && door_.clears_edge_noise()) {
    door_costmap_ = local_.costmap();
    door_.ClearEdgeNoise(door_costmap_);
    local_map = &door_costmap_;
  }
  follower_->costmap = local_map;
  planner_->local = local_map;
  follower_->pose_stamp =
      state.map_T_base ? std::optional<nav::Time>(state.map_T_base->stamp) : std::nullopt;
  DoorMission::Step door =
      door_.Tick(tick.now, pose, navigator_.state(), navigator_.failure(), local_map);
  if (door.start) {
    if (nav::Status s = navigator_.Start({*door.start}, tick.now); !s.ok()) {
      door.events.push_back({tick.now, navigator_.state(), s.code(), s.message()});
    }
  }
  if (door.cancel && nav::executive::IsActive(navigator_.state())) {
    navigator_.Cancel(tick.now, door.events.empty() ? "" : door.events.back().message);
  }
  for (auto& e : door.events) {
    events_.push_back(std::move(e));
    ++events_total_;
  }
  nav::Twist request = navigator_.Step(in);
  if (door.twist && !nav::executive::IsActive(navigator_.state())) request = *door.twist;

  // The safety gate, always.
  nav::executive::SafetyInput gate;
  gate.command = request;
  gate.now = tick.now;
  gate.estop_latched = state.estop_latched;
  if (state.perception) gate.camera_stamp = state.perception->stamp;
  if (state.odometry) gate.odometry_stamp = state.odometry->stamp;
  if (state.map_T_odom) gate.localization_stamp = state.map_T_odom->stamp;
  gate.velocity = in.velocity;
  if (pose) {
    gate.map_T_base = *pose;
    gate.local_costmap = local_map;
    gate.zone_speed_limit = local_.SpeedLimitAt(pose->translation());
  }
  gate.footprint = footprint_;
  const nav::executive::SafetyVerdict verdict = nav::executive::Gate(gate, options_.safety);
  if (!(verdict.command == request)) follower_->RecordSent(verdict.command);
  state.cmd_vel = nav::MakeStamped(tick.now, verdict.command);
  state.nav.gate_reason = std::string(verdict.code());
  state.nav.gate_message = verdict.message;
  Publish(tick, state);
}

void NavStage::Publish(const TickContext& tick, RuntimeState& state) {
  for (auto& e : navigator_.TakeEvents()) {
    LOG_INFO("nav") << nav::executive::ToString(e.state) << " (" << e.code << "): " << e.message;
    events_.push_back(std::move(e));
    ++events_total_;
  }
  while (events_.size() > kMaxEvents) events_.pop_front();
  NavStatus& s = state.nav;
  s.mission = navigator_.state();
  s.goal = navigator_.current_goal();
  s.waypoints_left = navigator_.waypoints_left();
  s.failure = navigator_.failure();
  if (!s.path || *s.path != navigator_.path()) {
    s.path = std::make_shared<const std::vector<nav::Pose2>>(navigator_.path());
  }
  s.control_status = std::string(nav::planning::ControlStatusCode(follower_->last.status));
  s.control_ms = follower_->control_ms;
  s.plan_ms = planner_->plan_ms;
  s.plans = planner_->plans;
  s.costmaps_current = local_.IsCurrent(tick.now) && (!map_ || global_.IsCurrent(tick.now));
  s.events.assign(events_.begin(), events_.end());
  s.events_total = events_total_;
  s.local_costmap = std::make_shared<const nav::costmap::Costmap>(local_.costmap());
  s.global_costmap = global_snapshot_;
  s.door = door_.status();
  s.moving_obstacles = tracker_.Moving();
  s.obstacle_points = obstacle_points_;
}

}  // namespace autochair::server
