// Maps and versions: list, create, import, export, edit into a new version, approve, activate.
#include "server/api/api_error.h"
#include "server/api/api_json.h"
#include "server/api/api_server.h"
#include "server/api/map_edits.h"
#include "server/api/map_transfer.h"

namespace autochair::server::api {

using maps::Role;

namespace {

Response Result(const Request& http, http::status code, const nav::Result<nlohmann::json>& r) {
  if (!r.ok()) return ErrorResponse(http, r.status());
  return JsonResponse(http, code, *r);
}

// The map and version ids of a request, with the version checked to belong to the map.
nav::Result<maps::MapVersionInfo> VersionOf(const ApiServer& a, const RouteRequest& r) {
  auto map = IdParam(r, "map");
  if (!map.ok()) return map.status();
  auto version = IdParam(r, "version");
  if (!version.ok()) return version.status();
  return a.store().GetVersion(*map, *version);
}

nav::Result<maps::MapServerMode> ModeParam(const RouteRequest& r) {
  auto it = r.query.find("mode");
  if (it == r.query.end() || it->second == "trinary") return maps::MapServerMode::kTrinary;
  if (it->second == "scale") return maps::MapServerMode::kScale;
  if (it->second == "raw") return maps::MapServerMode::kRaw;
  return BadRequest("mode must be trinary, scale or raw");
}

// The editor's save, in one transaction: destination and zone changes (PlaceChangesFromJson)
// and, when the body has edits (required with `need_version`), a new version made by applying
// them to `parent`. Any failure writes nothing.
nav::Result<maps::AppliedMapChanges> SaveChanges(const ApiServer& a, const RouteRequest& r,
                                                 bool need_version) {
  auto map = IdParam(r, "map");
  if (!map.ok()) return map.status();
  auto body = ParseJsonObject(r.http, {"parent", "edits", "note", "destinations", "zones",
                                       "delete_destinations", "delete_zones"});
  if (!body.ok()) return body.status();
  auto changes = PlaceChangesFromJson(*body);
  if (!changes.ok()) return changes.status();
  if (body->contains("note") && !(*body)["note"].is_string()) {
    return BadRequest("note must be a string");
  }
  if (need_version || body->contains("edits")) {
    if (!body->contains("parent") || !(*body)["parent"].is_number_integer()) {
      return BadRequest("parent must be a version id");
    }
    const std::int64_t parent = (*body)["parent"].get<std::int64_t>();
    auto info = a.store().GetVersion(*map, parent);
    if (!info.ok()) return info.status();
    auto grid = a.store().LoadGrid(parent);
    if (!grid.ok()) return grid.status();
    auto edited = ApplyMapEdits(*grid, body->value("edits", nlohmann::json()));
    if (!edited.ok()) return edited.status();
    changes->version =
        maps::MapChanges::NewVersion{std::move(edited).value(), parent, body->value("note", "")};
  } else if (body->contains("parent") || body->contains("note")) {
    return BadRequest("parent and note describe a new version: they need edits");
  }
  auto applied = a.store().ApplyChanges(*map, *changes, r.caller.name());
  if (applied.ok() && (!changes->zones.empty() || !changes->deleted_zones.empty())) {
    a.RefreshZonesIfActive(*map);
  }
  return applied;
}

}  // namespace

void AddMapRoutes(Router& router, const ApiServer& api) {
  const ApiServer* a = &api;
  router.Add({http::verb::get, "/api/v1/maps", Role::kViewer, "List maps", "maps", "", "",
              [a](const RouteRequest& r) {
                auto list = a->store().ListMaps();
                if (!list.ok()) return ErrorResponse(r.http, list.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*list));
              }});
  router.Add({http::verb::post, "/api/v1/maps", Role::kOperator, "Create an empty map (no version)",
              "maps", "MapCreate", "Map", [a](const RouteRequest& r) {
                auto body = ParseJsonObject(r.http, {"name"});
                if (!body.ok()) return ErrorResponse(r.http, body.status());
                auto name = StringField(*body, "name");
                if (!name.ok()) return ErrorResponse(r.http, name.status());
                auto map = a->store().CreateMap(*name, r.caller.name());
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                return JsonResponse(r.http, http::status::created, ToJson(*map));
              }});
  router.Add({http::verb::get, "/api/v1/maps/active", Role::kViewer,
              "The version the chair navigates on (null when none)", "maps", "", "",
              [a](const RouteRequest& r) {
                auto v = a->store().ActiveVersion();
                if (!v.ok()) return ErrorResponse(r.http, v.status());
                return JsonResponse(r.http, http::status::ok,
                                    v->has_value() ? ToJson(**v) : nlohmann::json(nullptr));
              }});
  router.Add({http::verb::post, "/api/v1/maps/import", Role::kOperator,
              "Import a ROS map_server map (YAML text and base64 PGM or PNG) as a new map or a new "
              "version of one; runs as a job (202, then GET /api/v1/jobs/{job})",
              "maps", "MapImport", "JobAccepted", [a](const RouteRequest& r) {
                auto body = ParseJsonObject(r.http, {"name", "yaml", "image_base64", "note"});
                if (!body.ok()) return ErrorResponse(r.http, body.status());
                auto name = StringField(*body, "name");
                auto yaml = StringField(*body, "yaml");
                auto image = StringField(*body, "image_base64");
                for (const auto* f : {&name, &yaml, &image}) {
                  if (!f->ok()) return ErrorResponse(r.http, f->status());
                }
                if (auto s = maps::ValidateName(*name, "name"); !s.ok())
                  return ErrorResponse(r.http, s);
                // Cheap checks now, so a bad request is a 400 and not a failed job.
                auto meta = maps::ParseMapServerYaml(*yaml, *name + ".yaml");
                if (!meta.ok()) return ErrorResponse(r.http, meta.status());
                const std::string note = body->value("note", "");
                const std::string author = r.caller.name();
                const std::int64_t job = a->jobs().Submit(
                    "map.import",
                    [a, name = *name, yaml = *yaml, image = *image, note,
                     author](const JobRunner::Report& report) -> nav::Result<nlohmann::json> {
                      report(0.1, "decoding");
                      auto bytes = DecodeBase64(image);
                      if (!bytes.ok()) return bytes.status();
                      report(0.3, "reading the image");
                      auto grid = ImportMapServer(yaml, *bytes, name);
                      if (!grid.ok()) return grid.status();
                      report(0.7, "storing");
                      // One transaction: a failed or interrupted import leaves no empty new map.
                      auto version = a->store().ImportVersion(name, *grid, author, note);
                      if (!version.ok()) return version.status();
                      return ToJson(*version);
                    });
                return JsonResponse(
                    r.http, http::status::accepted,
                    {{"job", job}, {"status_url", "/api/v1/jobs/" + std::to_string(job)}});
              }});
  router.Add({http::verb::get, "/api/v1/maps/{map}", Role::kViewer, "One map", "maps", "", "Map",
              [a](const RouteRequest& r) {
                auto id = IdParam(r, "map");
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                auto map = a->store().GetMap(*id);
                if (!map.ok()) return ErrorResponse(r.http, map.status());
                return JsonResponse(r.http, http::status::ok, ToJson(*map));
              }});
  router.Add({http::verb::delete_, "/api/v1/maps/{map}", Role::kOperator,
              "Delete a map with its versions, destinations and zones (not the active one)", "maps",
              "", "", [a](const RouteRequest& r) {
                auto id = IdParam(r, "map");
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                if (auto s = a->store().DeleteMap(*id, r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return JsonResponse(r.http, http::status::ok, {{"deleted", *id}});
              }});
  router.Add({http::verb::get, "/api/v1/maps/{map}/versions", Role::kViewer,
              "A map's versions, oldest first", "maps", "", "", [a](const RouteRequest& r) {
                auto id = IdParam(r, "map");
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                auto list = a->store().ListVersions(*id);
                if (!list.ok()) return ErrorResponse(r.http, list.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*list));
              }});
  router.Add({http::verb::post, "/api/v1/maps/{map}/versions", Role::kOperator,
              "Create a version from edit operations on a parent version (paint cells, line, "
              "rectangle or polygon as free, occupied or unknown), with optional destination and "
              "zone changes saved in the same transaction",
              "maps", "MapEdit", "MapVersion", [a](const RouteRequest& r) {
                auto saved = SaveChanges(*a, r, true);
                if (!saved.ok()) return ErrorResponse(r.http, saved.status());
                return JsonResponse(r.http, http::status::created, ToJson(*saved->version));
              }});
  router.Add({http::verb::post, "/api/v1/maps/{map}/changes", Role::kOperator,
              "Save the editor's changes at once: destinations and zones added, replaced or "
              "deleted, and a new version when edits are given; all or nothing (201 with a new "
              "version, else 200)",
              "maps", "MapChanges", "MapChangesResult", [a](const RouteRequest& r) {
                auto saved = SaveChanges(*a, r, false);
                if (!saved.ok()) return ErrorResponse(r.http, saved.status());
                const bool made = saved->version.has_value();
                return JsonResponse(
                    r.http, made ? http::status::created : http::status::ok,
                    {{"version", made ? ToJson(*saved->version) : nlohmann::json(nullptr)},
                     {"destinations", ToJsonList(saved->destinations)},
                     {"zones", ToJsonList(saved->zones)}});
              }});
  router.Add({http::verb::get, "/api/v1/maps/{map}/versions/{version}", Role::kViewer,
              "One version's metadata", "maps", "", "MapVersion", [a](const RouteRequest& r) {
                auto v = VersionOf(*a, r);
                if (!v.ok()) return ErrorResponse(r.http, v.status());
                return JsonResponse(r.http, http::status::ok, ToJson(*v));
              }});
  router.Add({http::verb::get, "/api/v1/maps/{map}/versions/{version}/export/{file}", Role::kViewer,
              "Export as ROS map_server files: map.yaml (?format=png names map.png), map.pgm, "
              "map.png (?mode=trinary|scale|raw), keepout.yaml and keepout.pgm (Nav2 keepout "
              "filter mask)",
              "maps", "", "", [a](const RouteRequest& r) {
                auto v = VersionOf(*a, r);
                if (!v.ok()) return ErrorResponse(r.http, v.status());
                auto mode = ModeParam(r);
                if (!mode.ok()) return ErrorResponse(r.http, mode.status());
                auto grid = a->store().LoadGrid(v->id);
                if (!grid.ok()) return ErrorResponse(r.http, grid.status());
                auto zones = a->store().ListZones(v->map_id);
                if (!zones.ok()) return ErrorResponse(r.http, zones.status());
                const bool png = r.query.count("format") && r.query.at("format") == "png";
                auto file = ExportMapFile(*grid, *zones, r.params.at("file"), *mode, png);
                if (!file.ok()) return ErrorResponse(r.http, file.status());
                Response res = MakeTextResponse(r.http, http::status::ok, std::move(file->bytes),
                                                file->content_type);
                res.set(http::field::content_disposition,
                        "attachment; filename=\"" + r.params.at("file") + "\"");
                return res;
              }});
  router.Add({http::verb::post, "/api/v1/maps/{map}/versions/{version}/approve", Role::kOperator,
              "Approve a version (once)", "maps", "", "MapVersion", [a](const RouteRequest& r) {
                auto v = VersionOf(*a, r);
                if (!v.ok()) return ErrorResponse(r.http, v.status());
                if (auto s = a->store().Approve(v->map_id, v->id, r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return Result(r.http, http::status::ok, [&]() -> nav::Result<nlohmann::json> {
                  auto again = a->store().GetVersion(v->map_id, v->id);
                  if (!again.ok()) return again.status();
                  return ToJson(*again);
                }());
              }});
  router.Add({http::verb::post, "/api/v1/maps/{map}/versions/{version}/activate", Role::kOperator,
              "Make an approved version the map the chair navigates on", "maps", "", "",
              [a](const RouteRequest& r) {
                auto v = VersionOf(*a, r);
                if (!v.ok()) return ErrorResponse(r.http, v.status());
                if (auto s = a->store().Activate(v->map_id, v->id, r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                if (auto s = a->LoadActiveMap(r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return JsonResponse(r.http, http::status::ok, {{"active", v->id}});
              }});
}

}  // namespace autochair::server::api
