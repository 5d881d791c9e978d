// The API's request handling without sockets: routing, roles, bad inputs, every resource.
#include <gmock/gmock.h>

#include "server/api/map_transfer.h"
#include "tests/server/api/api_fixture.h"

namespace autochair::server::api {
namespace {

using http::verb;
using ::testing::HasSubstr;

class ApiHandlerTest : public ApiFixture {
 protected:
  // A 40 x 30 map at 5 cm, imported and waited for; returns {map id, version id}.
  std::pair<std::int64_t, std::int64_t> ImportSmallMap(const std::string& name) {
    nav::Grid grid(Eigen::Vector2d(-1, -1), 0.05, 40, 30, nav::kCellFree);
    for (int x = 0; x < 40; ++x) grid.at({x, 0}) = nav::kCellOccupied;
    const maps::MapServerMetadata meta;
    const std::string pgm = maps::EncodePgm(maps::ImageFromGrid(grid, meta));
    maps::MapServerMetadata out = meta;
    out.image = "m.pgm";
    out.origin = grid.origin();
    const nlohmann::json body = {
        {"name", name}, {"yaml", maps::MapServerYaml(out)}, {"image_base64", EncodeBase64(pgm)}};
    Response res = Call(verb::post, "/api/v1/maps/import", operator_, body.dump());
    EXPECT_EQ(res.result(), http::status::accepted) << res.body();
    const auto job = api_->jobs().Wait(Json(res)["job"].get<std::int64_t>());
    EXPECT_TRUE(job && job->state == "done") << (job ? ToJson(*job).dump() : "no job");
    return {job->result["map"].get<std::int64_t>(), job->result["id"].get<std::int64_t>()};
  }
};

TEST_F(ApiHandlerTest, OpenRoutesNeedNoToken) {
  EXPECT_EQ(Call(verb::get, "/livez", "").result(), http::status::ok);
  EXPECT_EQ(Call(verb::get, "/api/v1/openapi.json", "").result(), http::status::ok);
  Response ready = Call(verb::get, "/readyz", "");
  EXPECT_EQ(ready[http::field::content_type], "application/health+json");
  const auto j = Json(ready);
  EXPECT_TRUE(j["checks"].contains("storage"));
  EXPECT_EQ(j["checks"]["storage"][0]["status"], "pass");
  // No stages: no camera, so not ready.
  EXPECT_EQ(j["status"], "fail");
  EXPECT_EQ(ready.result(), http::status::service_unavailable);
}

TEST_F(ApiHandlerTest, TokensAndRolesAreChecked) {
  Response none = Call(verb::get, "/api/v1/status", "");
  EXPECT_EQ(none.result(), http::status::unauthorized);
  EXPECT_EQ(ErrorCode(none), "unauthenticated");
  EXPECT_FALSE(none[http::field::www_authenticate].empty());
  EXPECT_EQ(Call(verb::get, "/api/v1/status", "ach_bogus").result(), http::status::unauthorized);
  EXPECT_EQ(Call(verb::get, "/api/v1/status", viewer_).result(), http::status::ok);
  // Viewers read only; riders drive; operators edit.
  EXPECT_EQ(Call(verb::post, "/api/v1/maps", viewer_, R"({"name":"x"})").result(),
            http::status::forbidden);
  EXPECT_EQ(Call(verb::post, "/api/v1/maps", rider_, R"({"name":"x"})").result(),
            http::status::forbidden);
  EXPECT_EQ(Call(verb::post, "/api/v1/goals", viewer_, R"({"pose":{"x":1,"y":1}})").result(),
            http::status::forbidden);
  EXPECT_EQ(Call(verb::post, "/api/v1/maps", operator_, R"({"name":"x"})").result(),
            http::status::created);
  // Stop is allowed to every role.
  EXPECT_EQ(Call(verb::post, "/api/v1/stop", viewer_).result(), http::status::accepted);
  EXPECT_EQ(Call(verb::post, "/api/v1/resume", viewer_).result(), http::status::forbidden);
  // Revoked tokens stop working.
  EXPECT_EQ(Call(verb::delete_, "/api/v1/accounts/vic", operator_).result(), http::status::ok);
  EXPECT_EQ(Call(verb::get, "/api/v1/status", viewer_).result(), http::status::unauthorized);
}

TEST_F(ApiHandlerTest, UnknownRoutesAndMethods) {
  EXPECT_EQ(ErrorCode(Call(verb::get, "/api/v1/nothing", operator_)), "not_found");
  Response wrong = Call(verb::delete_, "/api/v1/status", operator_);
  EXPECT_EQ(wrong.result(), http::status::method_not_allowed);
  EXPECT_EQ(wrong[http::field::allow], "GET");
  EXPECT_EQ(ErrorCode(Call(verb::get, "/api/v1/maps/abc", operator_)), "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::get, "/api/v1/maps/77", operator_)), "not_found");
}

TEST_F(ApiHandlerTest, BadBodiesAre4xxAndChangeNothing) {
  const auto before = store_->ListAudit(1000)->size();
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/maps", operator_, "{not json")), "invalid_json");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/maps", operator_, "[1,2]")), "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/maps", operator_, R"({"name":""})")),
            "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/maps", operator_, R"({"name":"a","x":1})")),
            "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"pose":{"x":"1","y":2}})")),
            "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"pose":{"x":1e999,"y":2}})")),
            "invalid_json");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"waypoints":[]})")),
            "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::put, "/api/v1/mode", operator_, R"({"mode":"turbo"})")),
            "invalid_argument");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/teleop", operator_, R"({"linear":9,"angular":0})")),
            "invalid_argument");
  Request text{verb::post, "/api/v1/maps", 11};
  text.set(http::field::authorization, "Bearer " + operator_);
  text.set(http::field::content_type, "text/plain");
  text.body() = R"({"name":"a"})";
  text.prepare_payload();
  EXPECT_EQ(api_->Handle(text, {}).result(), http::status::unsupported_media_type);
  EXPECT_EQ(store_->ListAudit(1000)->size(), before);
  EXPECT_TRUE(store_->ListMaps()->empty());
}

TEST_F(ApiHandlerTest, MapsImportEditApproveActivateExport) {
  const auto [map, v1] = ImportSmallMap("home");
  Response versions = Call(verb::get, "/api/v1/maps/" + std::to_string(map) + "/versions", viewer_);
  ASSERT_EQ(Json(versions).size(), 1u);
  EXPECT_EQ(Json(versions)[0]["source"], "import");

  const std::string base = "/api/v1/maps/" + std::to_string(map) + "/versions";
  const nlohmann::json edit = {
      {"parent", v1},
      {"edits",
       {{{"shape", "rectangle"}, {"value", "occupied"}, {"min", {0.0, 0.0}}, {"max", {0.2, 0.2}}},
        {{"shape", "line"}, {"value", "unknown"}, {"from", {-0.5, 0.3}}, {"to", {0.5, 0.3}}},
        {{"shape", "cells"}, {"value", "free"}, {"cells", {{0, 0}}}},
        {{"shape", "polygon"},
         {"value", "occupied"},
         {"points", {{0.4, 0.4}, {0.6, 0.4}, {0.5, 0.6}}}}}}};
  Response made = Call(verb::post, base, operator_, edit.dump());
  ASSERT_EQ(made.result(), http::status::created) << made.body();
  const std::int64_t v2 = Json(made)["id"];
  EXPECT_EQ(Json(made)["parent"], v1);
  auto g1 = store_->LoadGrid(v1);
  auto g2 = store_->LoadGrid(v2);
  ASSERT_TRUE(g1.ok() && g2.ok());
  EXPECT_EQ(g2->at({0, 0}), nav::kCellFree);  // the row-0 wall cell painted free
  EXPECT_EQ(g2->at(*g2->WorldToCell({0.1, 0.1})), nav::kCellOccupied);
  EXPECT_EQ(g2->at(*g2->WorldToCell({0.0, 0.3})), nav::kCellUnknown);
  EXPECT_EQ(g2->at(*g2->WorldToCell({0.5, 0.45})), nav::kCellOccupied);
  EXPECT_EQ(g1->at(*g1->WorldToCell({0.1, 0.1})), nav::kCellFree);  // the parent is unchanged

  const nlohmann::json bad = {{"parent", v1}, {"edits", {{{"shape", "blob"}, {"value", "free"}}}}};
  EXPECT_THAT(Call(verb::post, base, operator_, bad.dump()).body(), HasSubstr("edits[0]"));

  const std::string v2url = base + "/" + std::to_string(v2);
  EXPECT_EQ(ErrorCode(Call(verb::post, v2url + "/activate", operator_)), "conflict");
  EXPECT_EQ(Call(verb::post, v2url + "/approve", operator_).result(), http::status::ok);
  EXPECT_EQ(ErrorCode(Call(verb::post, v2url + "/approve", operator_)), "conflict");
  EXPECT_EQ(Call(verb::post, v2url + "/activate", operator_).result(), http::status::ok);
  EXPECT_EQ(Json(Call(verb::get, "/api/v1/maps/active", viewer_))["id"], v2);

  // Export: YAML + PGM read back as the same grid.
  Response yaml = Call(verb::get, v2url + "/export/map.yaml", viewer_);
  Response pgm = Call(verb::get, v2url + "/export/map.pgm", viewer_);
  ASSERT_EQ(yaml.result(), http::status::ok);
  auto back = ImportMapServer(yaml.body(), pgm.body(), "export");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, *g2);
  Response png = Call(verb::get, v2url + "/export/map.png?mode=raw", viewer_);
  EXPECT_EQ(png[http::field::content_type], "image/png");
  EXPECT_EQ(ErrorCode(Call(verb::get, v2url + "/export/map.gif", viewer_)), "not_found");
  EXPECT_EQ(ErrorCode(Call(verb::get, v2url + "/export/map.pgm?mode=fancy", viewer_)),
            "invalid_argument");
}

// The editor's save is one request: a bad zone (or any bad item) anywhere in it leaves no new
// version, no new place and no audit entry behind.
TEST_F(ApiHandlerTest, SavingEditsPlacesAndZonesIsAllOrNothing) {
  const auto [map, v1] = ImportSmallMap("home");
  const std::string base = "/api/v1/maps/" + std::to_string(map);
  Response hall = Call(verb::post, base + "/destinations", operator_,
                       R"({"name":"hall","pose":{"x":0,"y":0}})");
  ASSERT_EQ(hall.result(), http::status::created) << hall.body();
  const std::int64_t hall_id = Json(hall)["id"];
  const nlohmann::json square = {{0.0, 0.0}, {0.5, 0.0}, {0.5, 0.5}, {0.0, 0.5}};
  nlohmann::json save = {
      {"parent", v1},
      {"note", "wall and places"},
      {"edits",
       {{{"shape", "rectangle"}, {"value", "occupied"}, {"min", {0.0, 0.0}}, {"max", {0.2, 0.2}}}}},
      {"destinations",
       {{{"id", hall_id}, {"name", "front hall"}, {"pose", {{"x", 0.1}, {"y", 0.2}}}},
        {{"name", "kitchen"}, {"pose", {{"x", 0.5}, {"y", 0.5}, {"yaw", 1.0}}}}}},
      {"zones", {{{"name", "stairs"}, {"kind", "keep_out"}, {"polygon", square}}}}};
  const auto before = store_->ListAudit(1000)->size();
  const auto unchanged = [&](const std::string& why) {
    EXPECT_EQ(store_->ListVersions(map)->size(), 1u) << why;
    auto places = store_->ListDestinations(map);
    ASSERT_EQ(places->size(), 1u) << why;
    EXPECT_EQ((*places)[0].name, "hall") << why;
    EXPECT_TRUE(store_->ListZones(map)->empty()) << why;
    EXPECT_EQ(store_->ListAudit(1000)->size(), before) << why;
  };

  nlohmann::json bad = save;
  bad["zones"].push_back({{"name", "lava"}, {"kind", "keep_out"}, {"polygon", {{0, 0}, {1, 0}}}});
  for (const std::string route : {"/versions", "/changes"}) {
    Response res = Call(verb::post, base + route, operator_, bad.dump());
    EXPECT_EQ(res.result(), http::status::bad_request) << route;
    EXPECT_EQ(ErrorCode(res), "invalid_argument");
    EXPECT_THAT(res.body(), HasSubstr("zones[1]: polygon needs at least 3 corners"));
    unchanged(route + " with a bad zone");
  }
  // Failures only the database finds: a taken name, an unknown id.
  bad = save;
  bad["destinations"].push_back({{"name", "kitchen"}, {"pose", {{"x", 0}, {"y", 0}}}});
  EXPECT_EQ(ErrorCode(Call(verb::post, base + "/changes", operator_, bad.dump())),
            "already_exists");
  unchanged("a taken name");
  bad = save;
  bad["delete_zones"] = {12345};
  Response gone = Call(verb::post, base + "/changes", operator_, bad.dump());
  EXPECT_EQ(gone.result(), http::status::not_found);
  EXPECT_THAT(gone.body(), HasSubstr("delete_zones[0]"));
  unchanged("an unknown zone");
  bad = save;
  bad["zones"][0]["colour"] = "red";
  EXPECT_EQ(ErrorCode(Call(verb::post, base + "/changes", operator_, bad.dump())),
            "invalid_argument");
  bad = save;
  bad.erase("edits");
  EXPECT_THAT(Call(verb::post, base + "/changes", operator_, bad.dump()).body(),
              HasSubstr("need edits"));
  unchanged("unknown keys, a parent without edits");

  // The good save lands whole: version, both places, the zone.
  Response made = Call(verb::post, base + "/changes", operator_, save.dump());
  ASSERT_EQ(made.result(), http::status::created) << made.body();
  const auto j = Json(made);
  EXPECT_EQ(j["version"]["parent"], v1);
  EXPECT_EQ(j["version"]["note"], "wall and places");
  EXPECT_EQ(j["destinations"][0]["id"], hall_id);
  EXPECT_EQ(j["destinations"][1]["name"], "kitchen");
  EXPECT_EQ(j["zones"][0]["name"], "stairs");
  EXPECT_EQ(store_->ListVersions(map)->size(), 2u);
  EXPECT_EQ(store_->ListDestinations(map)->size(), 2u);
  EXPECT_EQ(store_->ListZones(map)->size(), 1u);
  // Places alone: no new version (200).
  const nlohmann::json places = {{"delete_destinations", {hall_id}},
                                 {"delete_zones", {j["zones"][0]["id"]}}};
  Response moved = Call(verb::post, base + "/changes", operator_, places.dump());
  ASSERT_EQ(moved.result(), http::status::ok) << moved.body();
  EXPECT_TRUE(Json(moved)["version"].is_null());
  EXPECT_EQ(store_->ListVersions(map)->size(), 2u);
  EXPECT_EQ(store_->ListDestinations(map)->size(), 1u);
  EXPECT_TRUE(store_->ListZones(map)->empty());
  EXPECT_EQ(Call(verb::post, base + "/changes", rider_, places.dump()).result(),
            http::status::forbidden);
}

TEST_F(ApiHandlerTest, KeepoutZonesExportAsANav2Mask) {
  const auto [map, v1] = ImportSmallMap("home");
  const std::string zones = "/api/v1/maps/" + std::to_string(map) + "/zones";
  const nlohmann::json zone = {{"name", "stairs"},
                               {"kind", "keep_out"},
                               {"polygon", {{0.0, 0.0}, {0.5, 0.0}, {0.5, 0.5}, {0.0, 0.5}}}};
  Response made = Call(verb::post, zones, operator_, zone.dump());
  ASSERT_EQ(made.result(), http::status::created) << made.body();
  EXPECT_EQ(ErrorCode(Call(verb::post, zones, operator_,
                           R"({"name":"z","kind":"slow","polygon":[[0,0],[1,0],[1,1]]})")),
            "invalid_argument");  // a slow zone needs a speed
  const std::string v = "/api/v1/maps/" + std::to_string(map) + "/versions/" + std::to_string(v1);
  Response yaml = Call(verb::get, v + "/export/keepout.yaml", viewer_);
  Response mask = Call(verb::get, v + "/export/keepout.pgm", viewer_);
  auto grid = ImportMapServer(yaml.body(), mask.body(), "keepout");
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->at(*grid->WorldToCell({0.25, 0.25})), nav::kCellOccupied);
  EXPECT_EQ(grid->at(*grid->WorldToCell({0.8, 0.2})), nav::kCellFree);
  EXPECT_EQ(grid->width(), 40);
}

TEST_F(ApiHandlerTest, DestinationsCrudAndGoalsToThem) {
  const auto [map, v1] = ImportSmallMap("home");
  const std::string base = "/api/v1/maps/" + std::to_string(map) + "/destinations";
  Response made =
      Call(verb::post, base, operator_, R"({"name":"kitchen","pose":{"x":0.5,"y":0.5,"yaw":1}})");
  ASSERT_EQ(made.result(), http::status::created) << made.body();
  const std::string one = base + "/" + std::to_string(Json(made)["id"].get<int>());
  EXPECT_EQ(
      ErrorCode(Call(verb::post, base, operator_, R"({"name":"kitchen","pose":{"x":0,"y":0}})")),
      "already_exists");
  EXPECT_EQ(
      Call(verb::put, one, operator_, R"({"name":"kitchen","pose":{"x":0.6,"y":0.5}})").result(),
      http::status::ok);
  EXPECT_DOUBLE_EQ(Json(Call(verb::get, one, viewer_))["pose"]["x"].get<double>(), 0.6);
  EXPECT_EQ(Json(Call(verb::get, base, viewer_)).size(), 1u);

  // Activate, then a goal to the destination is resolved to its pose.
  const std::string v = "/api/v1/maps/" + std::to_string(map) + "/versions/" + std::to_string(v1);
  ASSERT_EQ(Call(verb::post, v + "/approve", operator_).result(), http::status::ok);
  ASSERT_EQ(Call(verb::post, v + "/activate", operator_).result(), http::status::ok);
  Response goal = Call(verb::post, "/api/v1/goals", rider_, R"({"destination":"kitchen"})");
  ASSERT_EQ(goal.result(), http::status::created) << goal.body();
  EXPECT_EQ(Json(goal)["state"], "active");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"destination":"attic"})")),
            "not_found");
  EXPECT_EQ(Call(verb::get, "/api/v1/goals/" + std::to_string(Json(goal)["id"].get<int>()), viewer_)
                .result(),
            http::status::ok);
  EXPECT_EQ(Call(verb::post, "/api/v1/goals/cancel", rider_).result(), http::status::accepted);
  EXPECT_EQ(Call(verb::delete_, one, operator_).result(), http::status::ok);
  EXPECT_EQ(ErrorCode(Call(verb::get, one, viewer_)), "not_found");
}

TEST_F(ApiHandlerTest, MotionCommandsReachTheRuntime) {
  EXPECT_EQ(Call(verb::post, "/api/v1/stop", rider_, R"({"reason":"test"})").result(),
            http::status::accepted);
  runtime_->Tick();
  EXPECT_TRUE(runtime_->state().estop_latched);
  EXPECT_EQ(runtime_->state().estop_reason, "test");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"pose":{"x":1,"y":1}})")),
            "estop_latched");
  EXPECT_EQ(
      ErrorCode(Call(verb::post, "/api/v1/teleop", operator_, R"({"linear":0.2,"angular":0})")),
      "estop_latched");
  EXPECT_EQ(Call(verb::post, "/api/v1/resume", rider_).result(), http::status::accepted);
  runtime_->Tick();
  EXPECT_FALSE(runtime_->state().estop_latched);
  EXPECT_EQ(Call(verb::put, "/api/v1/mode", operator_, R"({"mode":"idle"})").result(),
            http::status::accepted);
  runtime_->Tick();
  EXPECT_EQ(runtime_->state().mode, "idle");
  EXPECT_EQ(ErrorCode(Call(verb::post, "/api/v1/goals", rider_, R"({"pose":{"x":1,"y":1}})")),
            "conflict");
  EXPECT_EQ(ErrorCode(Call(verb::put, "/api/v1/mode", operator_, R"({"mode":"mapping"})")),
            "not_implemented");
  EXPECT_EQ(Call(verb::post, "/api/v1/door/traverse", rider_).result(), http::status::accepted);
  EXPECT_EQ(Call(verb::post, "/api/v1/door/traverse", viewer_).result(), http::status::forbidden);
  EXPECT_EQ(
      Call(verb::post, "/api/v1/initial_pose", operator_, R"({"x":1,"y":2,"yaw":0.5})").result(),
      http::status::accepted);
  runtime_->Tick();
  ASSERT_TRUE(runtime_->state().initial_pose.has_value());
  EXPECT_DOUBLE_EQ(runtime_->state().initial_pose->value.y(), 2.0);
  EXPECT_EQ(
      Call(verb::post, "/api/v1/teleop", operator_, R"({"linear":0.2,"angular":0.1})").result(),
      http::status::accepted);
}

TEST_F(ApiHandlerTest, AccountsAndMe) {
  Response made =
      Call(verb::post, "/api/v1/accounts", operator_, R"({"name":"tab","role":"rider"})");
  ASSERT_EQ(made.result(), http::status::created);
  const std::string token = Json(made)["token"];
  EXPECT_EQ(Json(Call(verb::get, "/api/v1/me", token))["role"], "rider");
  EXPECT_EQ(
      ErrorCode(Call(verb::post, "/api/v1/accounts", operator_, R"({"name":"t","role":"god"})")),
      "invalid_argument");
  EXPECT_EQ(Json(Call(verb::get, "/api/v1/accounts", operator_)).size(), 4u);
  EXPECT_EQ(Call(verb::get, "/api/v1/accounts", rider_).result(), http::status::forbidden);
  EXPECT_GE(Json(Call(verb::get, "/api/v1/audit?limit=5", operator_)).size(), 1u);
}

TEST_F(ApiHandlerTest, MetricsCountRequestsByRouteAndStatus) {
  Call(verb::get, "/api/v1/status", viewer_);
  Call(verb::get, "/api/v1/status", "");
  Response m = Call(verb::get, "/metrics", viewer_);
  ASSERT_EQ(m.result(), http::status::ok);
  EXPECT_THAT(m.body(), HasSubstr("# TYPE autochair_http_requests_total counter"));
  EXPECT_THAT(m.body(),
              HasSubstr("autochair_http_requests_total{route=\"/api/v1/status\",method=\"GET\","
                        "status=\"401\"} 1"));
  EXPECT_THAT(m.body(), HasSubstr("autochair_tick_overruns_total"));
  EXPECT_THAT(m.body(), HasSubstr("autochair_ws_dropped_messages_total"));
  EXPECT_EQ(Call(verb::get, "/metrics", "").result(), http::status::unauthorized);
}

TEST_F(ApiHandlerTest, OpenApiListsEveryRoute) {
  const nlohmann::json doc = Json(Call(verb::get, "/api/v1/openapi.json", ""));
  EXPECT_EQ(doc["openapi"], "3.0.3");
  for (const Route& r : api_->router().routes()) {
    std::string method(http::to_string(r.method));
    for (auto& c : method) c = static_cast<char>(std::tolower(c));
    ASSERT_TRUE(doc["paths"].contains(r.pattern)) << r.pattern;
    EXPECT_TRUE(doc["paths"][r.pattern].contains(method)) << method << " " << r.pattern;
    const auto& op = doc["paths"][r.pattern][method];
    if (!r.request_schema.empty()) {
      EXPECT_TRUE(doc["components"]["schemas"].contains(r.request_schema)) << r.request_schema;
    }
    if (!r.response_schema.empty()) {
      EXPECT_TRUE(doc["components"]["schemas"].contains(r.response_schema)) << r.response_schema;
    }
    EXPECT_EQ(op.contains("security") && !op["security"].empty(), r.min_role.has_value())
        << r.pattern;
  }
  EXPECT_TRUE(doc["paths"].contains("/api/v1/ws"));
}

class RateLimitTest : public ApiFixture {
  void ConfigureOptions(ApiOptions& options) override {
    options.rate_limit_burst = 5;
    options.rate_limit_per_s = 0.1;
  }
};

TEST_F(RateLimitTest, TooManyRequestsGet429) {
  int limited = 0;
  for (int i = 0; i < 8; ++i) {
    Response res = Call(http::verb::get, "/api/v1/status", viewer_);
    if (res.result() == http::status::too_many_requests) {
      ++limited;
      EXPECT_FALSE(res[http::field::retry_after].empty());
      EXPECT_EQ(ErrorCode(res), "rate_limited");
    }
  }
  EXPECT_EQ(limited, 3);
  // Another client has its own budget; /livez is never limited.
  EXPECT_EQ(Call(http::verb::get, "/api/v1/status", rider_).result(), http::status::ok);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(Call(http::verb::get, "/livez", "").result(), http::status::ok);
}

}  // namespace
}  // namespace autochair::server::api
