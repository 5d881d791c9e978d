// Destinations and zones, per map.
#include "server/api/api_error.h"
#include "server/api/api_json.h"
#include "server/api/api_server.h"
#include "server/api/map_edits.h"

namespace autochair::server::api {

using maps::Role;

namespace {

nav::Result<nav::Pose2> PoseFrom(const nlohmann::json& j, const std::string& key) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_object()) return BadRequest(key + " must be {x, y, yaw}");
  auto x = NumberField(*it, "x");
  auto y = NumberField(*it, "y");
  auto yaw = NumberField(*it, "yaw", 0.0);
  for (const auto* v : {&x, &y, &yaw}) {
    if (!v->ok()) return BadRequest(key + ": " + v->status().message());
  }
  return nav::Pose2(*x, *y, *yaw);
}

nav::Result<maps::DestinationRecord> DestinationFrom(const RouteRequest& r, std::int64_t map,
                                                     std::int64_t id) {
  auto body = ParseJsonObject(r.http);
  if (!body.ok()) return body.status();
  auto d = DestinationFromJson(*body);
  if (!d.ok()) return d.status();
  d->id = id;
  d->map_id = map;
  return d;
}

nav::Result<maps::ZoneRecord> ZoneFrom(const RouteRequest& r, std::int64_t map, std::int64_t id) {
  auto body = ParseJsonObject(r.http);
  if (!body.ok()) return body.status();
  auto z = ZoneFromJson(*body);
  if (!z.ok()) return z.status();
  z->id = id;
  z->map_id = map;
  return z;
}

// CRUD routes for one kind of per-map record.
template <typename Record, typename List, typename Get, typename Put, typename Del, typename From>
void AddCrud(Router& router, const ApiServer* a, const std::string& plural,
             const std::string& param, const std::string& schema, List list, Get get, Put put,
             Del del, From from, bool zones) {
  const std::string base = "/api/v1/maps/{map}/" + plural;
  const std::string one = base + "/{" + param + "}";
  auto refresh = [a, zones](std::int64_t map) {
    if (zones) a->RefreshZonesIfActive(map);
  };
  router.Add({http::verb::get, base, Role::kViewer, "List a map's " + plural, plural, "", "",
              [a, list](const RouteRequest& r) {
                auto map = IdParam(r, "map");
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                auto items = list(a->store(), *map);
                if (!items.ok()) return ErrorResponse(r.http, items.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*items));
              }});
  router.Add({http::verb::post, base, Role::kOperator, "Add to a map's " + plural, plural, schema,
              schema, [a, put, from, refresh](const RouteRequest& r) {
                auto map = IdParam(r, "map");
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                nav::Result<Record> rec = from(r, *map, 0);
                if (!rec.ok()) return ErrorResponse(r.http, rec.status());
                auto saved = put(a->store(), *rec, r.caller.name());
                if (!saved.ok()) return ErrorResponse(r.http, saved.status());
                refresh(*map);
                return JsonResponse(r.http, http::status::created, ToJson(*saved));
              }});
  router.Add({http::verb::get, one, Role::kViewer, "One of a map's " + plural, plural, "", schema,
              [a, get, param](const RouteRequest& r) {
                auto map = IdParam(r, "map");
                auto id = IdParam(r, param);
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                auto item = get(a->store(), *map, *id);
                if (!item.ok()) return ErrorResponse(r.http, item.status());
                return JsonResponse(r.http, http::status::ok, ToJson(*item));
              }});
  router.Add({http::verb::put, one, Role::kOperator, "Replace one of a map's " + plural, plural,
              schema, schema, [a, put, from, param, refresh](const RouteRequest& r) {
                auto map = IdParam(r, "map");
                auto id = IdParam(r, param);
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                nav::Result<Record> rec = from(r, *map, *id);
                if (!rec.ok()) return ErrorResponse(r.http, rec.status());
                auto saved = put(a->store(), *rec, r.caller.name());
                if (!saved.ok()) return ErrorResponse(r.http, saved.status());
                refresh(*map);
                return JsonResponse(r.http, http::status::ok, ToJson(*saved));
              }});
  router.Add({http::verb::delete_, one, Role::kOperator, "Delete one of a map's " + plural, plural,
              "", "", [a, del, param, refresh](const RouteRequest& r) {
                auto map = IdParam(r, "map");
                auto id = IdParam(r, param);
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                if (auto s = del(a->store(), *map, *id, r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                refresh(*map);
                return JsonResponse(r.http, http::status::ok, {{"deleted", *id}});
              }});
}

}  // namespace

nav::Result<nav::Pose2> PoseFromJson(const nlohmann::json& j, const std::string& key) {
  return PoseFrom(j, key);
}

void AddPlaceRoutes(Router& router, const ApiServer& api) {
  using maps::MapStore;
  AddCrud<maps::DestinationRecord>(
      router, &api, "destinations", "destination", "Destination",
      [](MapStore& s, std::int64_t m) { return s.ListDestinations(m); },
      [](MapStore& s, std::int64_t m, std::int64_t id) { return s.GetDestination(m, id); },
      [](MapStore& s, const maps::DestinationRecord& d, const std::string& who) {
        return s.PutDestination(d, who);
      },
      [](MapStore& s, std::int64_t m, std::int64_t id, const std::string& who) {
        return s.DeleteDestination(m, id, who);
      },
      DestinationFrom, false);
  AddCrud<maps::ZoneRecord>(
      router, &api, "zones", "zone", "Zone",
      [](MapStore& s, std::int64_t m) { return s.ListZones(m); },
      [](MapStore& s, std::int64_t m, std::int64_t id) { return s.GetZone(m, id); },
      [](MapStore& s, const maps::ZoneRecord& z, const std::string& who) {
        return s.PutZone(z, who);
      },
      [](MapStore& s, std::int64_t m, std::int64_t id, const std::string& who) {
        return s.DeleteZone(m, id, who);
      },
      ZoneFrom, true);
}

}  // namespace autochair::server::api
