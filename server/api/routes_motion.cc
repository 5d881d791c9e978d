// Goals, stop and resume, mode, initial pose, door traversal and teleop.
#include "nav/core/log.h"
#include "nav/executive/navigator.h"
#include "server/api/api_error.h"
#include "server/api/api_json.h"
#include "server/api/api_server.h"

namespace autochair::server::api {

using maps::Role;

namespace {

constexpr std::size_t kMaxWaypoints = 50;

Response Accepted(const Request& http, nlohmann::json body = nlohmann::json::object()) {
  return JsonResponse(http, http::status::accepted, body);
}

// One stop: {"destination": name} or {"pose": {x, y, yaw}}. A destination of the active map
// is resolved to its pose here; other names go to the stack, which knows its own places.
nav::Result<GoalSpec> SpecFrom(const ApiServer& a, const nlohmann::json& j) {
  if (!j.is_object()) return BadRequest("a waypoint must be an object");
  if (auto s = OnlyKeys(j, {"destination", "pose"}); !s.ok()) return s;
  GoalSpec spec;
  if (j.contains("destination") == j.contains("pose")) {
    return BadRequest("give exactly one of destination or pose");
  }
  if (j.contains("pose")) {
    auto pose = PoseFromJson(j, "pose");
    if (!pose.ok()) return pose.status();
    spec.pose = *pose;
    return spec;
  }
  auto name = StringField(j, "destination");
  if (!name.ok()) return name.status();
  if (name->empty()) return BadRequest("destination must not be empty");
  spec.destination = *name;
  auto active = a.store().ActiveVersion();
  if (active.ok() && active->has_value()) {
    auto places = a.store().ListDestinations((*active)->map_id);
    if (places.ok()) {
      for (const auto& d : *places) {
        if (d.name == *name) spec.pose = d.pose;
      }
      if (!spec.pose) {
        return nav::Status::Error("not_found",
                                  "the active map has no destination \"" + *name + "\"");
      }
    }
  }
  return spec;
}

}  // namespace

void AddMotionRoutes(Router& router, const ApiServer& api) {
  const ApiServer* a = &api;
  router.Add(
      {http::verb::post, "/api/v1/goals", Role::kRider,
       "Start a mission: {destination}, {pose} or {waypoints: [...]} (replaces a running one)",
       "goals", "GoalRequest", "Goal", [a](const RouteRequest& r) {
         auto body = ParseJsonObject(r.http, {"destination", "pose", "waypoints"});
         if (!body.ok()) return ErrorResponse(r.http, body.status());
         GoalCommand cmd;
         cmd.source = r.caller.name();
         if (body->contains("waypoints")) {
           const auto& list = (*body)["waypoints"];
           if (!list.is_array() || list.empty() || list.size() > kMaxWaypoints) {
             return ErrorResponse(r.http, BadRequest("waypoints must be an array of 1..50 stops"));
           }
           if (body->size() != 1) {
             return ErrorResponse(r.http, BadRequest("waypoints excludes destination and pose"));
           }
           for (const auto& w : list) {
             auto spec = SpecFrom(*a, w);
             if (!spec.ok()) return ErrorResponse(r.http, spec.status());
             cmd.goals.push_back(*spec);
           }
         } else {
           auto spec = SpecFrom(*a, *body);
           if (!spec.ok()) return ErrorResponse(r.http, spec.status());
           cmd.goals.push_back(*spec);
         }
         const auto snap = a->runtime().snapshot();
         if (snap->state.estop_latched) {
           return ErrorResponse(
               r.http, nav::Status::Error("estop_latched", "the e-stop is latched; resume first"));
         }
         if (snap->state.mode != "localization") {
           return ErrorResponse(r.http, nav::Status::Error("conflict",
                                                           "goals need mode "
                                                           "\"localization\", not \"" +
                                                               snap->state.mode + "\""));
         }
         if (auto s = a->Post(cmd); !s.ok()) return ErrorResponse(r.http, s);
         auto goal = a->store().AddGoal(body->dump(), r.caller.name());
         if (!goal.ok()) {
           // The chair has the goal and drives to it: its record is what failed (a full or
           // read-only disk), which the rider need not wait on. Said in the answer and the log.
           nav::Log(nav::LogLevel::kWarning, "api",
                    "goal accepted but not recorded: " + goal.status().message());
           return JsonResponse(r.http, http::status::created,
                               {{"id", nullptr},
                                {"author", r.caller.name()},
                                {"spec", *body},
                                {"state", "active"},
                                {"recorded", false},
                                {"warning", goal.status().message()}});
         }
         return JsonResponse(r.http, http::status::created, ToJson(*goal));
       }});
  router.Add({http::verb::get, "/api/v1/goals", Role::kViewer, "Recent goals, newest first",
              "goals", "", "", [a](const RouteRequest& r) {
                auto list = a->store().ListGoals(50);
                if (!list.ok()) return ErrorResponse(r.http, list.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*list));
              }});
  router.Add(
      {http::verb::get, "/api/v1/goals/current", Role::kViewer,
       "The running mission as the stack sees it", "goals", "", "", [a](const RouteRequest& r) {
         return JsonResponse(r.http, http::status::ok, GoalMessage(*a->runtime().snapshot()));
       }});
  router.Add({http::verb::get, "/api/v1/goals/{goal}", Role::kViewer, "One goal and its outcome",
              "goals", "", "Goal", [a](const RouteRequest& r) {
                auto id = IdParam(r, "goal");
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                auto goal = a->store().GetGoal(*id);
                if (!goal.ok()) return ErrorResponse(r.http, goal.status());
                return JsonResponse(r.http, http::status::ok, ToJson(*goal));
              }});
  router.Add({http::verb::post, "/api/v1/goals/cancel", Role::kRider, "Cancel the running mission",
              "goals", "", "", [a](const RouteRequest& r) {
                if (auto s = a->Post(
                        CancelCommand{"Cancelled by " + r.caller.name() + ".", r.caller.name()});
                    !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return Accepted(r.http);
              }});
  router.Add(
      {http::verb::post, "/api/v1/stop", Role::kViewer,
       "Latch the e-stop (every role may stop the chair)", "motion", "", "",
       [a](const RouteRequest& r) {
         std::string reason = "STOP pressed by " + r.caller.name();
         if (!r.http.body().empty()) {
           auto body = ParseJsonObject(r.http);
           if (body.ok() && body->contains("reason") && (*body)["reason"].is_string()) {
             reason = (*body)["reason"].get<std::string>().substr(0, 200);
           }
         }
         // Stop is never refused, not even for a bad body or a full queue.
         a->runtime().Post(StopCommand{reason, r.caller.name()});
         (void)a->store().Audit(r.caller.name(), "stop", nlohmann::json{{"reason", reason}}.dump());
         return Accepted(r.http, {{"estop", "latched"}});
       }});
  router.Add({http::verb::post, "/api/v1/resume", Role::kRider, "Release a latched e-stop",
              "motion", "", "", [a](const RouteRequest& r) {
                if (auto s = a->Post(ResumeCommand{r.caller.name()}); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                (void)a->store().Audit(r.caller.name(), "resume", "{}");
                return Accepted(r.http, {{"estop", "released"}});
              }});
  router.Add(
      {http::verb::put, "/api/v1/mode", Role::kOperator,
       "Set the mode: idle, localization (mapping: 501 until SLAM lands)", "motion", "ModeRequest",
       "", [a](const RouteRequest& r) {
         auto body = ParseJsonObject(r.http, {"mode"});
         if (!body.ok()) return ErrorResponse(r.http, body.status());
         auto mode = StringField(*body, "mode");
         if (!mode.ok()) return ErrorResponse(r.http, mode.status());
         if (*mode == "mapping") {
           return ErrorResponse(r.http, nav::Status::Error("not_implemented",
                                                           "mapping mode needs SLAM, which this "
                                                           "build does not have yet"));
         }
         if (*mode != "idle" && *mode != "localization") {
           return ErrorResponse(r.http, BadRequest("mode must be idle, localization or mapping"));
         }
         if (*mode == "idle") {
           (void)a->Post(CancelCommand{"The chair was set to idle.", r.caller.name()});
         }
         if (auto s = a->Post(ModeCommand{*mode, r.caller.name()}); !s.ok()) {
           return ErrorResponse(r.http, s);
         }
         (void)a->store().Audit(r.caller.name(), "mode", nlohmann::json{{"mode", *mode}}.dump());
         return Accepted(r.http, {{"mode", *mode}});
       }});
  router.Add({http::verb::post, "/api/v1/initial_pose", Role::kOperator,
              "Tell the localization where the chair is ({x, y, yaw}, map frame)", "motion", "Pose",
              "", [a](const RouteRequest& r) {
                auto body = ParseJsonObject(r.http, {"x", "y", "yaw"});
                if (!body.ok()) return ErrorResponse(r.http, body.status());
                auto pose = PoseFromJson(nlohmann::json{{"pose", *body}}, "pose");
                if (!pose.ok()) return ErrorResponse(r.http, pose.status());
                InitialPoseCommand cmd;
                cmd.map_T_base = *pose;
                cmd.source = r.caller.name();
                if (auto s = a->Post(cmd); !s.ok()) return ErrorResponse(r.http, s);
                return Accepted(r.http, {{"note",
                                          "recorded; the current localization (simulator truth) "
                                          "does not use it yet"}});
              }});
  router.Add({http::verb::post, "/api/v1/door/traverse", Role::kRider,
              "Go through the door ahead: find it, line up, drive through, stop beyond", "motion",
              "", "", [a](const RouteRequest& r) {
                if (a->runtime().snapshot()->state.estop_latched) {
                  return ErrorResponse(
                      r.http,
                      nav::Status::Error("estop_latched", "the e-stop is latched; resume first"));
                }
                if (auto s = a->Post(DoorCommand{r.caller.name()}); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return Accepted(r.http);
              }});
  router.Add(
      {http::verb::post, "/api/v1/teleop", Role::kOperator,
       "Drive by hand for guided mapping: {linear, angular}; a dead-man stream (send at least "
       "every 300 ms or the chair stops); passes the safety gate",
       "motion", "Teleop", "", [a](const RouteRequest& r) {
         auto body = ParseJsonObject(r.http, {"linear", "angular"});
         if (!body.ok()) return ErrorResponse(r.http, body.status());
         auto linear = NumberField(*body, "linear");
         auto angular = NumberField(*body, "angular");
         if (!linear.ok()) return ErrorResponse(r.http, linear.status());
         if (!angular.ok()) return ErrorResponse(r.http, angular.status());
         if (std::abs(*linear) > 2.0 || std::abs(*angular) > 3.0) {
           return ErrorResponse(r.http, BadRequest("linear must be within ±2 m/s and angular "
                                                   "within ±3 rad/s"));
         }
         const auto snap = a->runtime().snapshot();
         if (nav::executive::IsActive(snap->state.nav.mission)) {
           return ErrorResponse(
               r.http,
               nav::Status::Error("mission_active", "a mission is driving; cancel it first"));
         }
         if (snap->state.estop_latched) {
           return ErrorResponse(
               r.http, nav::Status::Error("estop_latched", "the e-stop is latched; resume first"));
         }
         if (auto s = a->Post(TeleopCommand{{*linear, *angular}, r.caller.name()}); !s.ok()) {
           return ErrorResponse(r.http, s);
         }
         return Accepted(r.http, {{"timeout_s", a->options().teleop_timeout_s},
                                  {"max_speed", a->options().teleop_max_speed}});
       }});
}

}  // namespace autochair::server::api
