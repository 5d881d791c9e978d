#include "maps/map_store.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "maps/gray_image.h"
#include "maps/sqlite_statement.h"

namespace autochair::maps {
namespace {

using nav::Result;
using nav::Status;
using Lock = std::lock_guard<std::mutex>;

Status NotFound(const std::string& what) {
  return Status::Error("not_found", what + " does not exist");
}
Status Invalid(const std::string& message) { return Status::Error("invalid_argument", message); }

constexpr const char* kVersionColumns =
    "id, map_id, number, parent_id, source, author, note, width, height, resolution, origin_x, "
    "origin_y, created_utc, approved_utc, approved_by, length(grid_png)";

MapVersionInfo ReadVersion(const Statement& s) {
  MapVersionInfo v;
  v.id = s.Int(0);
  v.map_id = s.Int(1);
  v.number = s.Int(2);
  v.parent_id = s.OptInt(3);
  v.source = s.Text(4);
  v.author = s.Text(5);
  v.note = s.Text(6);
  v.width = static_cast<int>(s.Int(7));
  v.height = static_cast<int>(s.Int(8));
  v.resolution = s.Real(9);
  v.origin = {s.Real(10), s.Real(11)};
  v.created_utc = s.Text(12);
  v.approved_utc = s.OptText(13);
  v.approved_by = s.OptText(14);
  v.png_bytes = static_cast<std::size_t>(s.Int(15));
  return v;
}

constexpr const char* kMapQuery =
    "SELECT m.id, m.name, m.created_utc, m.created_by, "
    "(SELECT count(*) FROM map_versions v WHERE v.map_id = m.id), "
    "(SELECT max(v.id) FROM map_versions v WHERE v.map_id = m.id) FROM maps m";

MapInfo ReadMap(const Statement& s) {
  return {s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Int(4), s.OptInt(5)};
}

std::string PolygonJson(const std::vector<Eigen::Vector2d>& polygon) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : polygon) j.push_back({p.x(), p.y()});
  return j.dump();
}

std::vector<Eigen::Vector2d> ParsePolygon(const std::string& text) {
  std::vector<Eigen::Vector2d> out;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_array()) return out;
  for (const auto& p : j) {
    if (p.is_array() && p.size() == 2) out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

ZoneRecord ReadZone(const Statement& s) {
  return {s.Int(0), s.Int(1), s.Text(2), s.Text(3), s.Real(4), ParsePolygon(s.Text(5))};
}

DestinationRecord ReadDestination(const Statement& s) {
  return {s.Int(0), s.Int(1), s.Text(2), nav::Pose2(s.Real(3), s.Real(4), s.Real(5))};
}

GoalRecord ReadGoal(const Statement& s) {
  return {s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), s.OptText(5), s.Text(6), s.Text(7)};
}
constexpr const char* kGoalColumns =
    "id, created_utc, author, spec, state, finished_utc, failure_code, failure_message";

// A unique-name violation is already_exists; other failures stay storage errors.
Status Unique(const Statement& s, const std::string& what) {
  if (s.constraint_failed()) return Status::Error("already_exists", what + " already exists");
  return s.status();
}

bool Finite(double v) { return std::isfinite(v); }

Status ValidateGrid(const nav::Grid& grid) {
  if (grid.width() <= 0 || grid.height() <= 0) return Invalid("the grid is empty");
  if (!(grid.resolution() > 0) || !Finite(grid.origin().x()) || !Finite(grid.origin().y())) {
    return Invalid("the grid has a bad resolution or origin");
  }
  return Status::Ok();
}

Status ValidateDestination(const DestinationRecord& d) {
  if (Status s = ValidateName(d.name, "name"); !s.ok()) return s;
  if (!Finite(d.pose.x()) || !Finite(d.pose.y()) || !Finite(d.pose.yaw())) {
    return Invalid("pose must be finite");
  }
  return Status::Ok();
}

// An item's failure, named as the request names it: "zones[2]: polygon needs ...".
Status ItemError(const char* list, std::size_t index, const Status& s) {
  return Status::Error(s.code(),
                       std::string(list) + "[" + std::to_string(index) + "]: " + s.message());
}

}  // namespace

nav::Result<std::string> EncodeGridPng(const nav::Grid& grid) {
  GrayImage image;
  image.width = grid.width();
  image.height = grid.height();
  image.pixels.resize(grid.cells().size());
  for (std::size_t i = 0; i < grid.cells().size(); ++i) {
    image.pixels[i] = static_cast<std::uint8_t>(grid.cells()[i]);
  }
  return EncodePng(image);
}

nav::Result<nav::Grid> DecodeGridPng(const std::string& png, const Eigen::Vector2d& origin,
                                     double resolution) {
  auto image = DecodePng(png, "stored map version");
  if (!image.ok()) return image.status();
  nav::Grid grid(origin, resolution, image->width, image->height);
  for (std::size_t i = 0; i < grid.cells().size(); ++i) {
    grid.cells()[i] = static_cast<std::int8_t>(image->pixels[i]);
  }
  return grid;
}

Status ValidateName(const std::string& name, const std::string& field) {
  if (name.empty()) return Invalid(field + " must not be empty");
  if (name.size() > 100) return Invalid(field + " is longer than 100 characters");
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) return Invalid(field + " contains a control character");
  }
  return Status::Ok();
}

Status ValidateZone(const ZoneRecord& z) {
  if (Status s = ValidateName(z.name, "name"); !s.ok()) return s;
  if (z.kind != "keep_out" && z.kind != "slow") {
    return Invalid("kind must be \"keep_out\" or \"slow\"");
  }
  if (z.kind == "slow" && !(z.speed_limit > 0 && z.speed_limit <= 5)) {
    return Invalid("speed_limit of a slow zone must be within (0, 5] m/s");
  }
  if (!Finite(z.speed_limit) || z.speed_limit < 0) return Invalid("speed_limit must be >= 0");
  if (z.polygon.size() < 3) return Invalid("polygon needs at least 3 corners");
  if (z.polygon.size() > 1000) return Invalid("polygon has more than 1000 corners");
  for (const auto& p : z.polygon) {
    if (!Finite(p.x()) || !Finite(p.y())) return Invalid("polygon has a non-finite corner");
  }
  return Status::Ok();
}

Result<MapInfo> MapStore::CreateMap(const std::string& name, const std::string& actor) {
  if (Status s = ValidateName(name, "name"); !s.ok()) return s;
  Lock lock(db_.mutex());
  return CreateMapLocked(name, actor);
}

Result<MapInfo> MapStore::CreateMapLocked(const std::string& name, const std::string& actor) {
  const std::string now = NowUtc();
  Statement ins(db_.handle(), "INSERT INTO maps (name, created_utc, created_by) VALUES (?, ?, ?)",
                "create map");
  ins.Bind(1, name).Bind(2, now).Bind(3, actor);
  if (!ins.Exec().ok()) return Unique(ins, "a map named \"" + name + "\"");
  const std::int64_t id = sqlite3_last_insert_rowid(db_.handle());
  (void)AuditLocked(actor, "map.create", nlohmann::json{{"map", id}, {"name", name}}.dump());
  return MapInfo{id, name, now, actor, 0, std::nullopt};
}

Result<std::vector<MapInfo>> MapStore::ListMaps() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(), (std::string(kMapQuery) + " ORDER BY m.id").c_str(), "list maps");
  std::vector<MapInfo> out;
  while (s.Step()) out.push_back(ReadMap(s));
  if (!s.status().ok()) return s.status();
  return out;
}

Result<MapInfo> MapStore::GetMap(std::int64_t map_id) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(), (std::string(kMapQuery) + " WHERE m.id = ?").c_str(), "read map");
  s.Bind(1, map_id);
  if (s.Step()) return ReadMap(s);
  if (!s.status().ok()) return s.status();
  return NotFound("map " + std::to_string(map_id));
}

Status MapStore::DeleteMap(std::int64_t map_id, const std::string& actor) {
  Lock lock(db_.mutex());
  Statement active(db_.handle(),
                   "SELECT 1 FROM active_map a JOIN map_versions v ON v.id = a.version_id "
                   "WHERE v.map_id = ?",
                   "read the active map");
  active.Bind(1, map_id);
  if (active.Step()) return Status::Error("conflict", "the map is active; activate another first");
  // The cascade deletes versions, destinations and zones in this one statement, so parent
  // links between the deleted versions are checked only when all are gone.
  Statement del(db_.handle(), "DELETE FROM maps WHERE id = ?", "delete map");
  del.Bind(1, map_id);
  if (!del.Exec().ok()) return del.status();
  if (sqlite3_changes(db_.handle()) == 0) return NotFound("map " + std::to_string(map_id));
  return AuditLocked(actor, "map.delete", nlohmann::json{{"map", map_id}}.dump());
}

Result<MapVersionInfo> MapStore::AddVersion(std::int64_t map_id, const nav::Grid& grid,
                                            const std::string& source, const std::string& author,
                                            std::optional<std::int64_t> parent_id,
                                            const std::string& note) {
  if (Status s = ValidateGrid(grid); !s.ok()) return s;
  auto png = EncodeGridPng(grid);
  if (!png.ok()) return png.status();
  Lock lock(db_.mutex());
  return AddVersionLocked(map_id, grid, *png, source, author, parent_id, note);
}

Result<MapVersionInfo> MapStore::ImportVersion(const std::string& name, const nav::Grid& grid,
                                               const std::string& author, const std::string& note) {
  if (Status s = ValidateName(name, "name"); !s.ok()) return s;
  if (Status s = ValidateGrid(grid); !s.ok()) return s;
  auto png = EncodeGridPng(grid);
  if (!png.ok()) return png.status();
  Lock lock(db_.mutex());
  if (Status s = db_.Exec("BEGIN IMMEDIATE", "begin importing a map"); !s.ok()) return s;
  auto version = [&]() -> Result<MapVersionInfo> {
    Statement find(db_.handle(), "SELECT id FROM maps WHERE name = ?", "read map");
    find.Bind(1, name);
    std::int64_t map_id = 0;
    if (find.Step()) {
      map_id = find.Int(0);
    } else if (!find.status().ok()) {
      return find.status();
    } else {
      auto created = CreateMapLocked(name, author);
      if (!created.ok()) return created.status();
      map_id = created->id;
    }
    return AddVersionLocked(map_id, grid, *png, "import", author, std::nullopt, note);
  }();
  if (!version.ok()) {
    (void)db_.Exec("ROLLBACK", "roll back the import");
    return version.status();
  }
  if (Status s = db_.Exec("COMMIT", "commit the import"); !s.ok()) {
    (void)db_.Exec("ROLLBACK", "roll back the import");
    return s;
  }
  return version;
}

Status MapStore::MapExistsLocked(std::int64_t map_id) const {
  Statement m(db_.handle(), "SELECT 1 FROM maps WHERE id = ?", "read map");
  m.Bind(1, map_id);
  if (m.Step()) return Status::Ok();
  return m.status().ok() ? NotFound("map " + std::to_string(map_id)) : m.status();
}

Result<MapVersionInfo> MapStore::AddVersionLocked(std::int64_t map_id, const nav::Grid& grid,
                                                  const std::string& png, const std::string& source,
                                                  const std::string& author,
                                                  std::optional<std::int64_t> parent_id,
                                                  const std::string& note) {
  if (Status s = MapExistsLocked(map_id); !s.ok()) return s;
  if (parent_id) {
    Statement p(db_.handle(), "SELECT map_id FROM map_versions WHERE id = ?", "read parent");
    p.Bind(1, *parent_id);
    if (!p.Step() || p.Int(0) != map_id) {
      return Invalid("parent " + std::to_string(*parent_id) + " is not a version of map " +
                     std::to_string(map_id));
    }
  }
  const std::string now = NowUtc();
  // The number is computed in the same statement, so two writers cannot pick the same one.
  Statement ins(db_.handle(),
                "INSERT INTO map_versions (map_id, number, parent_id, source, author, note, width, "
                "height, resolution, origin_x, origin_y, grid_png, created_utc) VALUES (?1, "
                "(SELECT coalesce(max(number), 0) + 1 FROM map_versions WHERE map_id = ?1), ?2, "
                "?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
                "add map version");
  ins.Bind(1, map_id)
      .Bind(2, parent_id)
      .Bind(3, source)
      .Bind(4, author)
      .Bind(5, note)
      .Bind(6, grid.width())
      .Bind(7, grid.height())
      .Bind(8, grid.resolution())
      .Bind(9, grid.origin().x())
      .Bind(10, grid.origin().y())
      .BindBlob(11, png)
      .Bind(12, now);
  if (!ins.Exec().ok()) {
    if (ins.constraint_failed()) return Invalid("bad version source \"" + source + "\"");
    return ins.status();
  }
  const std::int64_t id = sqlite3_last_insert_rowid(db_.handle());
  (void)AuditLocked(author, "map.version.add",
                    nlohmann::json{{"map", map_id}, {"version", id}, {"source", source}}.dump());
  return GetVersionLocked(id);
}

Result<MapVersionInfo> MapStore::GetVersionLocked(std::int64_t version_id) const {
  Statement s(
      db_.handle(),
      (std::string("SELECT ") + kVersionColumns + " FROM map_versions WHERE id = ?").c_str(),
      "read map version");
  s.Bind(1, version_id);
  if (s.Step()) return ReadVersion(s);
  if (!s.status().ok()) return s.status();
  return NotFound("map version " + std::to_string(version_id));
}

Result<std::vector<MapVersionInfo>> MapStore::ListVersions(std::int64_t map_id) const {
  if (auto m = GetMap(map_id); !m.ok()) return m.status();
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              (std::string("SELECT ") + kVersionColumns +
               " FROM map_versions WHERE map_id = ? ORDER BY number")
                  .c_str(),
              "list map versions");
  s.Bind(1, map_id);
  std::vector<MapVersionInfo> out;
  while (s.Step()) out.push_back(ReadVersion(s));
  if (!s.status().ok()) return s.status();
  return out;
}

Result<MapVersionInfo> MapStore::GetVersion(std::int64_t map_id, std::int64_t version_id) const {
  Lock lock(db_.mutex());
  auto v = GetVersionLocked(version_id);
  if (v.ok() && v->map_id != map_id) {
    return NotFound("version " + std::to_string(version_id) + " of map " + std::to_string(map_id));
  }
  return v;
}

Result<std::string> MapStore::LoadGridPng(std::int64_t version_id) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(), "SELECT grid_png FROM map_versions WHERE id = ?", "read map grid");
  s.Bind(1, version_id);
  if (s.Step()) return s.Blob(0);
  if (!s.status().ok()) return s.status();
  return NotFound("map version " + std::to_string(version_id));
}

Result<nav::Grid> MapStore::LoadGrid(std::int64_t version_id) const {
  Result<MapVersionInfo> info = Status::Error("not_found", "");
  {
    Lock lock(db_.mutex());
    info = GetVersionLocked(version_id);
  }
  if (!info.ok()) return info.status();
  auto png = LoadGridPng(version_id);
  if (!png.ok()) return png.status();
  auto grid = DecodeGridPng(*png, info->origin, info->resolution);
  if (grid.ok() && (grid->width() != info->width || grid->height() != info->height)) {
    return Status::Error("storage_error", "map version " + std::to_string(version_id) +
                                              ": stored image size differs from its record");
  }
  return grid;
}

Status MapStore::Approve(std::int64_t map_id, std::int64_t version_id, const std::string& actor) {
  auto v = GetVersion(map_id, version_id);
  if (!v.ok()) return v.status();
  if (v->approved_utc) return Status::Error("conflict", "the version is already approved");
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "UPDATE map_versions SET approved_utc = ?, approved_by = ? WHERE id = ? AND "
              "approved_utc IS NULL",
              "approve map version");
  s.Bind(1, NowUtc()).Bind(2, actor).Bind(3, version_id);
  if (!s.Exec().ok()) return s.status();
  return AuditLocked(actor, "map.version.approve",
                     nlohmann::json{{"map", map_id}, {"version", version_id}}.dump());
}

Status MapStore::Activate(std::int64_t map_id, std::int64_t version_id, const std::string& actor) {
  auto v = GetVersion(map_id, version_id);
  if (!v.ok()) return v.status();
  if (!v->approved_utc) {
    return Status::Error("conflict", "only an approved version can be made active");
  }
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "INSERT INTO active_map (singleton, version_id) VALUES (1, ?) "
              "ON CONFLICT (singleton) DO UPDATE SET version_id = excluded.version_id",
              "activate map version");
  s.Bind(1, version_id);
  if (!s.Exec().ok()) return s.status();
  return AuditLocked(actor, "map.version.activate",
                     nlohmann::json{{"map", map_id}, {"version", version_id}}.dump());
}

Result<std::optional<MapVersionInfo>> MapStore::ActiveVersion() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(), "SELECT version_id FROM active_map", "read the active map");
  if (!s.Step()) {
    if (!s.status().ok()) return s.status();
    return std::optional<MapVersionInfo>();
  }
  auto v = GetVersionLocked(s.Int(0));
  if (!v.ok()) return v.status();
  return std::optional<MapVersionInfo>(*v);
}

Result<std::vector<DestinationRecord>> MapStore::ListDestinations(std::int64_t map_id) const {
  if (auto m = GetMap(map_id); !m.ok()) return m.status();
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT id, map_id, name, x, y, yaw FROM destinations WHERE map_id = ? ORDER BY id",
              "list destinations");
  s.Bind(1, map_id);
  std::vector<DestinationRecord> out;
  while (s.Step()) out.push_back(ReadDestination(s));
  if (!s.status().ok()) return s.status();
  return out;
}

Result<DestinationRecord> MapStore::GetDestination(std::int64_t map_id, std::int64_t id) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT id, map_id, name, x, y, yaw FROM destinations WHERE map_id = ? AND id = ?",
              "read destination");
  s.Bind(1, map_id).Bind(2, id);
  if (s.Step()) return ReadDestination(s);
  if (!s.status().ok()) return s.status();
  return NotFound("destination " + std::to_string(id) + " of map " + std::to_string(map_id));
}

Result<DestinationRecord> MapStore::PutDestination(const DestinationRecord& d,
                                                   const std::string& actor) {
  if (Status s = ValidateDestination(d); !s.ok()) return s;
  Lock lock(db_.mutex());
  return PutDestinationLocked(d, actor);
}

Result<DestinationRecord> MapStore::PutDestinationLocked(const DestinationRecord& d,
                                                         const std::string& actor) {
  if (Status s = MapExistsLocked(d.map_id); !s.ok()) return s;
  if (d.id != 0) {
    Statement old(db_.handle(), "SELECT 1 FROM destinations WHERE map_id = ? AND id = ?",
                  "read destination");
    old.Bind(1, d.map_id).Bind(2, d.id);
    if (!old.Step()) {
      if (!old.status().ok()) return old.status();
      return NotFound("destination " + std::to_string(d.id) + " of map " +
                      std::to_string(d.map_id));
    }
  }
  Statement s(db_.handle(),
              d.id == 0
                  ? "INSERT INTO destinations (map_id, name, x, y, yaw) VALUES (?, ?, ?, ?, ?)"
                  : "UPDATE destinations SET map_id = ?, name = ?, x = ?, y = ?, yaw = ? "
                    "WHERE id = ?",
              "save destination");
  s.Bind(1, d.map_id).Bind(2, d.name).Bind(3, d.pose.x()).Bind(4, d.pose.y()).Bind(5, d.pose.yaw());
  if (d.id != 0) s.Bind(6, d.id);
  if (!s.Exec().ok()) return Unique(s, "a destination named \"" + d.name + "\" on this map");
  DestinationRecord out = d;
  if (d.id == 0) out.id = sqlite3_last_insert_rowid(db_.handle());
  (void)AuditLocked(
      actor, "destination.put",
      nlohmann::json{{"map", d.map_id}, {"destination", out.id}, {"name", d.name}}.dump());
  return out;
}

Status MapStore::DeleteDestination(std::int64_t map_id, std::int64_t id, const std::string& actor) {
  Lock lock(db_.mutex());
  return DeleteDestinationLocked(map_id, id, actor);
}

Status MapStore::DeleteDestinationLocked(std::int64_t map_id, std::int64_t id,
                                         const std::string& actor) {
  Statement s(db_.handle(), "DELETE FROM destinations WHERE map_id = ? AND id = ?",
              "delete destination");
  s.Bind(1, map_id).Bind(2, id);
  if (!s.Exec().ok()) return s.status();
  if (sqlite3_changes(db_.handle()) == 0) {
    return NotFound("destination " + std::to_string(id) + " of map " + std::to_string(map_id));
  }
  return AuditLocked(actor, "destination.delete",
                     nlohmann::json{{"map", map_id}, {"destination", id}}.dump());
}

Result<std::vector<ZoneRecord>> MapStore::ListZones(std::int64_t map_id) const {
  if (auto m = GetMap(map_id); !m.ok()) return m.status();
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT id, map_id, name, kind, speed_limit, polygon FROM zones WHERE map_id = ? "
              "ORDER BY id",
              "list zones");
  s.Bind(1, map_id);
  std::vector<ZoneRecord> out;
  while (s.Step()) out.push_back(ReadZone(s));
  if (!s.status().ok()) return s.status();
  return out;
}

Result<ZoneRecord> MapStore::GetZone(std::int64_t map_id, std::int64_t id) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT id, map_id, name, kind, speed_limit, polygon FROM zones WHERE map_id = ? "
              "AND id = ?",
              "read zone");
  s.Bind(1, map_id).Bind(2, id);
  if (s.Step()) return ReadZone(s);
  if (!s.status().ok()) return s.status();
  return NotFound("zone " + std::to_string(id) + " of map " + std::to_string(map_id));
}

Result<ZoneRecord> MapStore::PutZone(const ZoneRecord& z, const std::string& actor) {
  if (Status s = ValidateZone(z); !s.ok()) return s;
  Lock lock(db_.mutex());
  return PutZoneLocked(z, actor);
}

Result<ZoneRecord> MapStore::PutZoneLocked(const ZoneRecord& z, const std::string& actor) {
  if (Status s = MapExistsLocked(z.map_id); !s.ok()) return s;
  if (z.id != 0) {
    Statement old(db_.handle(), "SELECT 1 FROM zones WHERE map_id = ? AND id = ?", "read zone");
    old.Bind(1, z.map_id).Bind(2, z.id);
    if (!old.Step()) {
      if (!old.status().ok()) return old.status();
      return NotFound("zone " + std::to_string(z.id) + " of map " + std::to_string(z.map_id));
    }
  }
  Statement s(db_.handle(),
              z.id == 0 ? "INSERT INTO zones (map_id, name, kind, speed_limit, polygon) VALUES "
                          "(?, ?, ?, ?, ?)"
                        : "UPDATE zones SET map_id = ?, name = ?, kind = ?, speed_limit = ?, "
                          "polygon = ? WHERE id = ?",
              "save zone");
  s.Bind(1, z.map_id)
      .Bind(2, z.name)
      .Bind(3, z.kind)
      .Bind(4, z.kind == "slow" ? z.speed_limit : 0.0)
      .Bind(5, PolygonJson(z.polygon));
  if (z.id != 0) s.Bind(6, z.id);
  if (!s.Exec().ok()) return s.status();
  ZoneRecord out = z;
  if (z.id == 0) out.id = sqlite3_last_insert_rowid(db_.handle());
  if (out.kind != "slow") out.speed_limit = 0.0;
  (void)AuditLocked(actor, "zone.put",
                    nlohmann::json{{"map", z.map_id}, {"zone", out.id}, {"kind", z.kind}}.dump());
  return out;
}

Status MapStore::DeleteZone(std::int64_t map_id, std::int64_t id, const std::string& actor) {
  Lock lock(db_.mutex());
  return DeleteZoneLocked(map_id, id, actor);
}

Status MapStore::DeleteZoneLocked(std::int64_t map_id, std::int64_t id, const std::string& actor) {
  Statement s(db_.handle(), "DELETE FROM zones WHERE map_id = ? AND id = ?", "delete zone");
  s.Bind(1, map_id).Bind(2, id);
  if (!s.Exec().ok()) return s.status();
  if (sqlite3_changes(db_.handle()) == 0) {
    return NotFound("zone " + std::to_string(id) + " of map " + std::to_string(map_id));
  }
  return AuditLocked(actor, "zone.delete", nlohmann::json{{"map", map_id}, {"zone", id}}.dump());
}

Result<AppliedMapChanges> MapStore::ApplyChanges(std::int64_t map_id, const MapChanges& changes,
                                                 const std::string& actor) {
  // What can be checked without the database is checked first, outside the lock.
  for (std::size_t i = 0; i < changes.destinations.size(); ++i) {
    if (Status s = ValidateDestination(changes.destinations[i]); !s.ok()) {
      return ItemError("destinations", i, s);
    }
  }
  for (std::size_t i = 0; i < changes.zones.size(); ++i) {
    if (Status s = ValidateZone(changes.zones[i]); !s.ok()) return ItemError("zones", i, s);
  }
  std::string png;
  if (changes.version) {
    if (Status s = ValidateGrid(changes.version->grid); !s.ok()) return s;
    auto encoded = EncodeGridPng(changes.version->grid);
    if (!encoded.ok()) return encoded.status();
    png = std::move(encoded).value();
  }
  Lock lock(db_.mutex());
  if (Status s = db_.Exec("BEGIN IMMEDIATE", "begin saving map changes"); !s.ok()) return s;
  auto applied = [&]() -> Result<AppliedMapChanges> {
    if (Status s = MapExistsLocked(map_id); !s.ok()) return s;
    AppliedMapChanges out;
    for (std::size_t i = 0; i < changes.deleted_destinations.size(); ++i) {
      Status s = DeleteDestinationLocked(map_id, changes.deleted_destinations[i], actor);
      if (!s.ok()) return ItemError("delete_destinations", i, s);
    }
    for (std::size_t i = 0; i < changes.deleted_zones.size(); ++i) {
      Status s = DeleteZoneLocked(map_id, changes.deleted_zones[i], actor);
      if (!s.ok()) return ItemError("delete_zones", i, s);
    }
    for (std::size_t i = 0; i < changes.destinations.size(); ++i) {
      DestinationRecord d = changes.destinations[i];
      d.map_id = map_id;
      auto saved = PutDestinationLocked(d, actor);
      if (!saved.ok()) return ItemError("destinations", i, saved.status());
      out.destinations.push_back(*saved);
    }
    for (std::size_t i = 0; i < changes.zones.size(); ++i) {
      ZoneRecord z = changes.zones[i];
      z.map_id = map_id;
      auto saved = PutZoneLocked(z, actor);
      if (!saved.ok()) return ItemError("zones", i, saved.status());
      out.zones.push_back(*saved);
    }
    if (const auto& v = changes.version) {
      auto version = AddVersionLocked(map_id, v->grid, png, "edit", actor, v->parent_id, v->note);
      if (!version.ok()) return version.status();
      out.version = *version;
    }
    return out;
  }();
  if (!applied.ok()) {
    (void)db_.Exec("ROLLBACK", "roll back map changes");
    return applied.status();
  }
  if (Status s = db_.Exec("COMMIT", "commit map changes"); !s.ok()) {
    (void)db_.Exec("ROLLBACK", "roll back map changes");
    return s;
  }
  return applied;
}

Result<GoalRecord> MapStore::AddGoal(const std::string& spec_json, const std::string& author) {
  Lock lock(db_.mutex());
  const std::string now = NowUtc();
  Statement end(db_.handle(),
                "UPDATE goals SET state = 'superseded', finished_utc = ? WHERE state = 'active'",
                "supersede goal");
  end.Bind(1, now);
  if (!end.Exec().ok()) return end.status();
  Statement ins(db_.handle(), "INSERT INTO goals (created_utc, author, spec) VALUES (?, ?, ?)",
                "record goal");
  ins.Bind(1, now).Bind(2, author).Bind(3, spec_json);
  if (!ins.Exec().ok()) return ins.status();
  const std::int64_t id = sqlite3_last_insert_rowid(db_.handle());
  (void)AuditLocked(author, "goal.create", nlohmann::json{{"goal", id}}.dump());
  return GoalRecord{id, now, author, spec_json, "active", std::nullopt, "", ""};
}

Result<GoalRecord> MapStore::GetGoal(std::int64_t id) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              (std::string("SELECT ") + kGoalColumns + " FROM goals WHERE id = ?").c_str(),
              "read goal");
  s.Bind(1, id);
  if (s.Step()) return ReadGoal(s);
  if (!s.status().ok()) return s.status();
  return NotFound("goal " + std::to_string(id));
}

Result<std::vector<GoalRecord>> MapStore::ListGoals(int limit) const {
  Lock lock(db_.mutex());
  Statement s(
      db_.handle(),
      (std::string("SELECT ") + kGoalColumns + " FROM goals ORDER BY id DESC LIMIT ?").c_str(),
      "list goals");
  s.Bind(1, limit);
  std::vector<GoalRecord> out;
  while (s.Step()) out.push_back(ReadGoal(s));
  if (!s.status().ok()) return s.status();
  return out;
}

Result<std::optional<GoalRecord>> MapStore::ActiveGoal() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              (std::string("SELECT ") + kGoalColumns +
               " FROM goals WHERE state = 'active' ORDER BY id DESC LIMIT 1")
                  .c_str(),
              "read the active goal");
  if (s.Step()) return std::optional<GoalRecord>(ReadGoal(s));
  if (!s.status().ok()) return s.status();
  return std::optional<GoalRecord>();
}

Status MapStore::FinishActiveGoal(const std::string& state, const std::string& failure_code,
                                  const std::string& failure_message) {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "UPDATE goals SET state = ?, finished_utc = ?, failure_code = ?, failure_message = ? "
              "WHERE state = 'active'",
              "finish goal");
  s.Bind(1, state).Bind(2, NowUtc()).Bind(3, failure_code).Bind(4, failure_message);
  return s.Exec();
}

Status MapStore::Audit(const std::string& actor, const std::string& action,
                       const std::string& detail_json) {
  Lock lock(db_.mutex());
  return AuditLocked(actor, action, detail_json);
}

Status MapStore::AuditLocked(const std::string& actor, const std::string& action,
                             const std::string& detail_json) {
  Statement s(db_.handle(),
              "INSERT INTO audit_log (time_utc, actor, action, detail) VALUES (?, ?, ?, ?)",
              "write audit log");
  s.Bind(1, NowUtc()).Bind(2, actor).Bind(3, action).Bind(4, detail_json);
  return s.Exec();
}

Result<std::vector<AuditEntry>> MapStore::ListAudit(int limit) const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(),
              "SELECT id, time_utc, actor, action, detail FROM audit_log ORDER BY id DESC LIMIT ?",
              "read audit log");
  s.Bind(1, limit);
  std::vector<AuditEntry> out;
  while (s.Step()) out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4)});
  if (!s.status().ok()) return s.status();
  return out;
}

Status MapStore::Ping() const {
  Lock lock(db_.mutex());
  Statement s(db_.handle(), "SELECT count(*) FROM active_map", "query the database");
  s.Step();
  return s.status();
}

}  // namespace autochair::maps
