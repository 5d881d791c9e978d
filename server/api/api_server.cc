#include "server/api/api_server.h"

#include <boost/beast/websocket.hpp>
#include <chrono>

#include "nav/core/log.h"
#include "nav/executive/navigator.h"
#include "server/api/api_error.h"
#include "server/api/telemetry.h"

namespace autochair::server::api {
namespace {

std::string_view BearerToken(const Request& request) {
  const auto header = request[http::field::authorization];
  if (header.size() > 7 && (header.substr(0, 7) == "Bearer " || header.substr(0, 7) == "bearer ")) {
    return {header.data() + 7, header.size() - 7};
  }
  return {};
}

std::string SameOrigin(const Request& request, const char* scheme) {
  return std::string(scheme) + "://" + std::string(request[http::field::host]);
}

}  // namespace

ApiServer::ApiServer(boost::asio::io_context& ioc, const ApiOptions& options, Runtime& runtime,
                     maps::MapStore& store, maps::AccountStore& accounts, std::size_t body_limit)
    : ioc_(ioc),
      options_(options),
      runtime_(runtime),
      store_(store),
      accounts_(accounts),
      body_limit_(body_limit),
      limiter_(options.rate_limit_per_s, options.rate_limit_burst),
      hub_(std::make_shared<WsHub>(options, metrics_)) {
  jobs_ = std::make_unique<JobRunner>(
      [hub = hub_](const JobState& job) { hub->PublishMessage("progress", ToJson(job)); });
  metrics_.Describe("autochair_http_requests_total", "counter",
                    "HTTP requests by route, method and status");
  metrics_.Describe("autochair_goals_total", "counter", "missions ended, by outcome");
  AddRoutes();
}

ApiServer::~ApiServer() { Shutdown(); }

void ApiServer::Shutdown() {
  if (hub_) hub_->CloseAll();
}

void ApiServer::AddRoutes() {
  AddSystemRoutes(router_, *this);
  AddMapRoutes(router_, *this);
  AddPlaceRoutes(router_, *this);
  AddMotionRoutes(router_, *this);
  AddAccountRoutes(router_, *this);
}

nav::Status ApiServer::Post(Command command) const {
  if (!runtime_.Post(std::move(command))) {
    return nav::Status::Error("queue_full", "the stack is busy; try again");
  }
  return nav::Status::Ok();
}

nav::Result<maps::Account> ApiServer::Authenticate(const Request& request, bool allow_query) const {
  std::string token(BearerToken(request));
  if (token.empty() && allow_query) {
    const auto query = QueryOf(TargetOf(request));
    if (auto it = query.find("access_token"); it != query.end()) token = it->second;
    // Browsers cannot set headers on a WebSocket: a subprotocol "autochair.token.<token>".
    const std::string protocols(request[http::field::sec_websocket_protocol]);
    const std::string prefix = "autochair.token.";
    if (auto p = protocols.find(prefix); token.empty() && p != std::string::npos) {
      const auto end = protocols.find_first_of(", ", p);
      token = protocols.substr(p + prefix.size(),
                               end == std::string::npos ? end : end - p - prefix.size());
    }
  }
  if (token.empty()) {
    return nav::Status::Error("unauthenticated", "this route needs a bearer token");
  }
  return accounts_.Authenticate(token);
}

Response ApiServer::Handle(const Request& request, const ClientInfo& client) const {
  const std::string_view path = PathOf(TargetOf(request));
  if (path == "/livez") return LivezResponse(request);  // the hot path: no lookups at all
  const auto started = std::chrono::steady_clock::now();
  const Router::Match match = router_.Find(request.method(), path);
  const std::string route = match.route ? match.route->pattern : "unmatched";
  auto finish = [&](Response res) {
    metrics_.Add("autochair_http_requests_total",
                 {{"route", route},
                  {"method", std::string(http::to_string(request.method()))},
                  {"status", std::to_string(res.result_int())}});
    latency_.Add(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count());
    return res;
  };
  if (!match.route) {
    if (!match.allow.empty()) {
      Response res = ErrorResponse(
          request,
          nav::Status::Error("method_not_allowed", std::string(path) + " answers " + match.allow));
      res.set(http::field::allow, match.allow);
      return finish(std::move(res));
    }
    return finish(ErrorResponse(
        request, nav::Status::Error("not_found", "no route for " + std::string(path))));
  }
  // The session refuses large bodies before reading them; this covers requests that reach the
  // handler another way (tests, fuzzing) with the same limit.
  const std::size_t body_limit = BodyLimit(request) > 0 ? BodyLimit(request) : body_limit_;
  if (request.body().size() > body_limit) {
    return finish(ErrorResponse(
        request,
        nav::Status::Error("payload_too_large",
                           "request body exceeds " + std::to_string(body_limit) + " bytes")));
  }
  RouteRequest req{request, match.params, QueryOf(TargetOf(request)), Caller{}};
  std::string limit_key = "addr:" + client.address;
  if (match.route->min_role) {
    auto account = Authenticate(request, false);
    if (!account.ok()) {
      // Refusals count against the address: a flood of bad tokens gets 429 like any other.
      if (auto limited = RateLimited(request, limit_key)) return finish(std::move(*limited));
      Response res = ErrorResponse(request, account.status());
      res.set(http::field::www_authenticate, "Bearer realm=\"autochair\"");
      return finish(std::move(res));
    }
    if (static_cast<int>(account->role) < static_cast<int>(*match.route->min_role)) {
      return finish(ErrorResponse(
          request,
          nav::Status::Error("forbidden", "this needs the " +
                                              std::string(ToString(*match.route->min_role)) +
                                              " role; " + account->name + " is " +
                                              std::string(ToString(account->role)))));
    }
    limit_key = "account:" + account->name;
    req.caller.account = std::move(account).value();
  }
  if (path != "/readyz") {
    if (auto limited = RateLimited(request, limit_key)) return finish(std::move(*limited));
  }
  try {
    return finish(match.route->handler(req));
  } catch (const std::exception& e) {
    LOG_ERROR("api") << route << ": " << e.what();
    return finish(ErrorResponse(request, nav::Status::Error("internal", "internal error")));
  }
}

std::optional<Response> ApiServer::RateLimited(const Request& request,
                                               const std::string& key) const {
  double retry = 0;
  if (limiter_.Allow(key, std::chrono::steady_clock::now(), &retry)) return std::nullopt;
  Response res =
      ErrorResponse(request, nav::Status::Error("rate_limited", "too many requests; slow down"));
  res.set(http::field::retry_after, std::to_string(static_cast<int>(std::ceil(retry))));
  return res;
}

std::size_t ApiServer::BodyLimit(const Request& headers) const {
  const std::string_view path = PathOf(TargetOf(headers));
  if (path == "/api/v1/maps/import" || (path.rfind("/api/v1/maps/", 0) == 0 && path.size() > 9 &&
                                        path.substr(path.size() - 9) == "/versions")) {
    return static_cast<std::size_t>(options_.import_body_limit_mb) << 20;
  }
  return 0;  // the listener's own limit (server.http.body_limit_bytes)
}

std::optional<Response> ApiServer::CheckUpgrade(const Request& request,
                                                const ClientInfo& client) const {
  auto refuse = [&](const nav::Status& s) -> std::optional<Response> {
    metrics_.Add("autochair_http_requests_total",
                 {{"route", "/api/v1/ws"},
                  {"method", "GET"},
                  {"status", std::to_string(static_cast<int>(HttpStatusFor(s)))}});
    return ErrorResponse(request, s);
  };
  if (PathOf(TargetOf(request)) != "/api/v1/ws") {
    return refuse(nav::Status::Error("not_found", "no WebSocket at this path; use /api/v1/ws"));
  }
  const std::string origin(request[http::field::origin]);
  if (!origin.empty() && origin != SameOrigin(request, "http") &&
      origin != SameOrigin(request, "https") &&
      std::find(options_.allowed_origins.begin(), options_.allowed_origins.end(), origin) ==
          options_.allowed_origins.end()) {
    return refuse(nav::Status::Error("forbidden", "origin " + origin + " is not allowed"));
  }
  const std::string protocols(request[http::field::sec_websocket_protocol]);
  if (protocols.find(kWsSubprotocol) == std::string::npos) {
    return refuse(nav::Status::Error(
        "invalid_argument", std::string("the WebSocket subprotocol must be ") + kWsSubprotocol));
  }
  auto account = Authenticate(request, true);
  if (!account.ok()) {
    // As for REST: refused upgrades count against the address.
    if (auto limited = RateLimited(request, "addr:" + client.address)) {
      metrics_.Add("autochair_http_requests_total",
                   {{"route", "/api/v1/ws"}, {"method", "GET"}, {"status", "429"}});
      return limited;
    }
    return refuse(account.status());
  }
  if (hub_->clients() >= options_.ws_max_clients) {
    return refuse(nav::Status::Error("unavailable", "too many WebSocket clients"));
  }
  return std::nullopt;
}

void ApiServer::TakeWebSocket(boost::beast::tcp_stream stream, Request request,
                              const ClientInfo&) const {
  auto account = Authenticate(request, true);
  metrics_.Add("autochair_http_requests_total",
               {{"route", "/api/v1/ws"}, {"method", "GET"}, {"status", "101"}});
  hub_->Accept(std::move(stream), std::move(request), account.ok() ? account->name : "");
}

void ApiServer::TakeSecureWebSocket(TlsStream stream, Request request, const ClientInfo&) const {
  auto account = Authenticate(request, true);
  metrics_.Add("autochair_http_requests_total",
               {{"route", "/api/v1/ws"}, {"method", "GET"}, {"status", "101"}});
  hub_->Accept(std::move(stream), std::move(request), account.ok() ? account->name : "");
}

void ApiServer::OnTick(std::shared_ptr<const Snapshot> snapshot) {
  hub_->Publish(snapshot);
  // The store is written on the I/O threads, never on the tick thread.
  boost::asio::post(ioc_, [this, snapshot] { TrackGoal(*snapshot); });
}

void ApiServer::OnSample(std::shared_ptr<const Snapshot> sample, double sample_ms) {
  hub_->PublishSample(std::move(sample), sample_ms);
}

void ApiServer::TrackGoal(const Snapshot& snapshot) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  const auto mission = snapshot.state.nav.mission;
  const bool active = nav::executive::IsActive(mission);
  if (mission_was_active_ && !active) {
    const std::string outcome(nav::executive::ToString(mission));
    metrics_.Add("autochair_goals_total", {{"outcome", outcome}});
    const auto& failure = snapshot.state.nav.failure;
    const std::string state = mission == nav::executive::MissionState::kArrived     ? "arrived"
                              : mission == nav::executive::MissionState::kCancelled ? "cancelled"
                              : mission == nav::executive::MissionState::kStopped   ? "stopped"
                                                                                    : "failed";
    (void)store_.FinishActiveGoal(state, failure.code(), failure.message());
  }
  mission_was_active_ = active;
}

nav::Status ApiServer::LoadActiveMap(const std::string& source) const {
  auto active = store_.ActiveVersion();
  if (!active.ok()) return active.status();
  if (!active->has_value()) return nav::Status::Ok();
  auto grid = store_.LoadGrid((*active)->id);
  if (!grid.ok()) return grid.status();
  SetMapCommand map;
  map.grid = std::make_shared<const nav::Grid>(std::move(grid).value());
  // The stack's own map (the simulated world) has version 1: stored versions count above it.
  map.version = 1000000 + static_cast<std::uint64_t>((*active)->id);
  map.source = source;
  if (auto s = Post(std::move(map)); !s.ok()) return s;
  RefreshZonesIfActive((*active)->map_id);
  return nav::Status::Ok();
}

void ApiServer::RefreshZonesIfActive(std::int64_t map_id) const {
  auto active = store_.ActiveVersion();
  if (!active.ok() || !active->has_value() || (*active)->map_id != map_id) return;
  auto zones = store_.ListZones(map_id);
  if (!zones.ok()) return;
  SetZonesCommand cmd;
  for (const auto& z : *zones) {
    cmd.zones.push_back(
        {z.kind == "slow" ? nav::costmap::Zone::Kind::kSlow : nav::costmap::Zone::Kind::kKeepOut,
         z.polygon, z.speed_limit, z.name});
  }
  cmd.source = "map store";
  (void)Post(std::move(cmd));
}

Response ApiServer::Readyz(const Request& request) const {
  const auto snap = runtime_.snapshot();
  const RuntimeState& s = snap->state;
  nlohmann::json checks = nlohmann::json::object();
  std::string overall = "pass";
  auto check = [&](const std::string& name, const std::string& status, const std::string& output,
                   const nlohmann::json& observed) {
    nlohmann::json c = {{"status", status}};
    if (!output.empty()) c["output"] = output;
    if (!observed.is_null()) c["observedValue"] = observed;
    checks[name] = nlohmann::json::array({c});
    if (status == "fail") overall = "fail";
    if (status == "warn" && overall == "pass") overall = "warn";
  };
  auto age = [&](std::optional<nav::Time> t) -> nlohmann::json {
    if (!t) return nullptr;
    return nav::ToSeconds(s.now - *t);
  };
  const bool ticking = s.tick > 0;
  const auto frame_age = age(s.frame ? std::optional<nav::Time>(s.frame->stamp) : std::nullopt);
  const bool camera_ok =
      ticking && s.camera_status.connected && !frame_age.is_null() && frame_age.get<double>() < 1.0;
  // Frames late enough for the safety gate to stop the chair, but not yet gone: a warning (the
  // chair stands until they are fresh again), not a failure that takes the service out.
  const bool camera_late = camera_ok && s.nav.gate_reason == "stale_camera";
  check("camera",
        camera_late ? "warn"
        : camera_ok ? "pass"
                    : "fail",
        camera_late ? "camera frames late: the chair is stopped until they are fresh"
        : camera_ok ? ""
                    : (s.camera_status.detail.empty() ? "no recent frame" : s.camera_status.detail),
        frame_age);
  const bool drive_ok = ticking && s.drive_status.connected && s.drive_status.faults.empty();
  check("drive", drive_ok ? "pass" : "fail",
        drive_ok ? ""
                 : (s.drive_status.detail.empty() ? "drive not connected" : s.drive_status.detail),
        nullptr);
  const auto loc_age =
      age(s.map_T_odom ? std::optional<nav::Time>(s.map_T_odom->stamp) : std::nullopt);
  const bool loc_ok = !loc_age.is_null() && loc_age.get<double>() < 2.0;
  check("localization", loc_ok ? "pass" : "fail", loc_ok ? "" : "not localized", loc_age);
  const nav::Status db = store_.Ping();
  check("storage", db.ok() ? "pass" : "fail", db.ok() ? "" : db.message(), nullptr);
  check("loop", snap->loop.last_tick_ms * runtime_.options().control_hz < 1000.0 ? "pass" : "warn",
        "", snap->loop.last_tick_ms);
  if (s.estop_latched) check("estop", "warn", "e-stop latched: " + s.estop_reason, nullptr);
  const nlohmann::json body = {{"status", overall}, {"checks", checks}};
  Response res = MakeTextResponse(
      request, overall == "fail" ? http::status::service_unavailable : http::status::ok,
      body.dump(), "application/health+json");
  return res;
}

Response ApiServer::Metrics(const Request& request) const {
  const auto snap = runtime_.snapshot();
  const RuntimeState& s = snap->state;
  auto gauge = [&](const std::string& name, const std::string& help, double v) {
    metrics_.Describe(name, "gauge", help);
    metrics_.Set(name, {}, v);
  };
  gauge("autochair_tick_last_ms", "wall time of the last control tick, ms",
        snap->loop.last_tick_ms);
  gauge("autochair_tick_max_ms", "worst control tick so far, ms", snap->loop.max_tick_ms);
  metrics_.Describe("autochair_tick_overruns_total", "counter", "ticks that started late");
  metrics_.Set("autochair_tick_overruns_total", {}, static_cast<double>(snap->loop.overruns));
  metrics_.Describe("autochair_ticks_total", "counter", "control ticks run");
  metrics_.Set("autochair_ticks_total", {}, static_cast<double>(s.tick));
  metrics_.Describe("autochair_commands_dropped_total", "counter",
                    "commands refused because the runtime's queue was full");
  metrics_.Set("autochair_commands_dropped_total", {},
               static_cast<double>(snap->loop.dropped_commands));
  gauge("autochair_camera_frame_age_seconds", "age of the newest camera frame, s",
        s.frame ? nav::ToSeconds(s.now - s.frame->stamp) : -1.0);
  gauge("autochair_localization_age_seconds", "age of the newest localization correction, s",
        s.map_T_odom ? nav::ToSeconds(s.now - s.map_T_odom->stamp) : -1.0);
  gauge("autochair_control_ms", "wall time of the last local controller step, ms",
        s.nav.control_ms);
  gauge("autochair_plan_ms", "wall time of the last global plan, ms", s.nav.plan_ms);
  gauge("autochair_estop_latched", "1 while the e-stop is latched", s.estop_latched ? 1 : 0);
  gauge("autochair_http_request_p99_ms", "99th percentile of recent API request times, ms",
        latency_.Quantile(0.99));
  return MakeTextResponse(request, http::status::ok, metrics_.Render(),
                          "text/plain; version=0.0.4; charset=utf-8");
}

}  // namespace autochair::server::api
