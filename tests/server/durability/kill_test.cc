// The real autochaird killed with SIGKILL (the chair's computer losing power) at random moments
// while several clients save maps through the HTTP API: imports, edits into new versions,
// editor saves with destinations, empty maps created and deleted, approvals and activations.
// Every acknowledged write must survive every kill, and nothing half-written may ever show:
//   - with the server dead, the database passes PRAGMA integrity_check and foreign_key_check,
//     every version row has a grid that decodes to its recorded size, every acknowledged
//     version is there with the same metadata and content checksum, an unacknowledged save is
//     there whole or not at all, and the data folder holds only the database and its WAL;
//   - after the restart, the API lists exactly the maps, versions, destinations and active
//     version the clients know of, and exports the same content.
// Seeded: the kill delays and every client's choices come from fixed seeds (which request a
// kill lands in still depends on timing; the checks hold for any of them).
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "maps/map_store.h"
#include "tests/server/durability/durability_support.h"

namespace autochair::durability {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr unsigned kSeed = 20240611;
constexpr int kKills = 110;
constexpr int kClients = 4;
constexpr int kMaxKillDelayMs = 300;
constexpr int kWidth = 24;  // cells of every map
constexpr int kHeight = 16;
constexpr double kResolution = 0.05;  // m
constexpr int kMaxImportedMaps = 12;

nav::Grid Geometry() {
  return nav::Grid(Eigen::Vector2d(-0.6, -0.4), kResolution, kWidth, kHeight);
}

struct Version {
  std::int64_t id = 0, map = 0, number = 0;
  std::optional<std::int64_t> parent;
  std::string source, note, created_utc;
  std::int64_t png_bytes = 0;
  std::vector<std::int8_t> cells;
  bool approved = false;
  bool approve_sent = false;  // sent, no answer: it may have landed
  int life = 0;               // the life that wrote it (its content is checked over HTTP then)
};

struct Map {
  std::int64_t id = 0;
  std::string name;
  bool imported = false;  // "imp-...": made by an import, never empty
  bool delete_sent = false;
};

struct Destination {
  std::int64_t id = 0, map = 0;
  std::string name;
  double x = 0, y = 0;
  bool delete_sent = false;
};

// A save sent without an acknowledgement: all of it landed, or none of it.
struct PendingSave {
  std::string kind;  // import, edit, changes, create
  std::string tag;   // the note of its version, the name of its map (create), destinations tag/i
  std::string map_name;
  std::int64_t map = 0;
  std::optional<std::int64_t> parent;
  std::optional<std::vector<std::int8_t>> cells;  // its version's content, when it makes one
  std::vector<std::pair<std::string, std::pair<double, double>>> destinations;
  std::vector<std::int64_t> deleted_destinations;
};

// What the clients know: every acknowledged write, and the writes in doubt.
struct Model {
  std::mutex mutex;
  std::map<std::int64_t, Map> maps;
  std::map<std::int64_t, Version> versions;
  std::map<std::int64_t, Destination> destinations;
  std::vector<PendingSave> pending;
  std::vector<std::int64_t> pending_map_deletes;
  std::optional<std::int64_t> active;
  std::optional<std::int64_t> activate_sent;
  std::vector<std::string> unexpected;  // answers no correct server gives
  int acknowledged = 0;
};

Version VersionFromJson(const json& j, std::vector<std::int8_t> cells, int life) {
  Version v;
  v.id = j.at("id").get<std::int64_t>();
  v.map = j.at("map").get<std::int64_t>();
  v.number = j.at("number").get<std::int64_t>();
  if (!j.at("parent").is_null()) v.parent = j.at("parent").get<std::int64_t>();
  v.source = j.at("source").get<std::string>();
  v.note = j.at("note").get<std::string>();
  v.created_utc = j.at("created_utc").get<std::string>();
  v.png_bytes = j.at("png_bytes").get<std::int64_t>();
  v.approved = !j.at("approved_utc").is_null();
  v.cells = std::move(cells);
  v.life = life;
  return v;
}

std::vector<std::int8_t> RandomCells(std::mt19937& rng) {
  std::vector<std::int8_t> cells(kWidth * kHeight);
  for (auto& c : cells) {
    const unsigned r = rng() % 10;
    c = r < 6 ? nav::kCellFree : r < 9 ? nav::kCellOccupied : nav::kCellUnknown;
  }
  return cells;
}

// One client: a seeded stream of map writes until the server goes away.
class Client {
 public:
  Client(Model& model, int index, int life, int port, std::string token)
      : m_(model),
        index_(index),
        life_(life),
        port_(port),
        token_(std::move(token)),
        rng_(kSeed * 7919u + static_cast<unsigned>(life) * 131u + static_cast<unsigned>(index)) {}

  // Runs until a request gets no answer (the kill) or `stop`.
  void Run(const std::atomic<bool>& stop) {
    while (!stop.load() && Step()) {
    }
  }

 private:
  std::string Tag() {
    return "c" + std::to_string(index_) + "-l" + std::to_string(life_) + "-" +
           std::to_string(counter_++);
  }
  void Unexpected(const std::string& what, const HttpResponse& r) {
    std::lock_guard<std::mutex> lock(m_.mutex);
    m_.unexpected.push_back(what + ": HTTP " + std::to_string(r.status) + " " + r.body);
  }
  template <typename T>
  std::optional<T> Pick(const std::vector<T>& items) {
    if (items.empty()) return std::nullopt;
    return items[rng_() % items.size()];
  }

  bool Step() {
    const unsigned r = rng_() % 100;
    if (index_ == 0 && r < 20) return Approve();
    if (index_ == 0 && r < 35) return Activate();
    if (r < 45) return Import();
    if (r < 65) return Edit(false);
    if (r < 85) return Edit(true);
    if (r < 93) return CreateMap();
    return DeleteMap();
  }

  bool Import() {
    std::vector<std::string> names;
    {
      std::lock_guard<std::mutex> lock(m_.mutex);
      for (const auto& [id, map] : m_.maps) {
        if (map.imported) names.push_back(map.name);
      }
    }
    const std::string tag = Tag();
    std::string name = "imp-" + tag;
    if (names.size() >= kMaxImportedMaps || (!names.empty() && rng_() % 3 != 0)) {
      name = *Pick(names);
    }
    nav::Grid grid = Geometry();
    grid.cells() = RandomCells(rng_);
    PendingSave pending{"import", tag, name, 0, std::nullopt, grid.cells(), {}, {}};
    HttpResponse r =
        Http(port_, "POST", "/api/v1/maps/import", token_, ImportBody(name, grid, tag).dump());
    if (r.status == 202) r = WaitForJob(port_, token_, r.Json().value("job", 0));
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) {
      m_.pending.push_back(pending);
      return false;
    }
    const json job = r.Json();
    if (!r.ok() || job.value("state", "") != "done") {
      m_.unexpected.push_back("import " + name + ": HTTP " + std::to_string(r.status) + " " +
                              r.body);
      return true;
    }
    Version v = VersionFromJson(job.at("result"), grid.cells(), life_);
    if (!m_.maps.count(v.map)) m_.maps[v.map] = Map{v.map, name, true, false};
    m_.versions[v.id] = v;
    ++m_.acknowledged;
    return true;
  }

  // An edit into a new version (versions route), or an editor save (changes route) with
  // destinations added and deleted and, half the time, an edit.
  bool Edit(bool changes) {
    std::optional<Version> parent;
    std::vector<std::int64_t> deletable;
    {
      std::lock_guard<std::mutex> lock(m_.mutex);
      std::vector<Version> all;
      for (const auto& [id, v] : m_.versions) all.push_back(v);
      parent = Pick(all);
      for (auto& [id, d] : m_.destinations) {
        if (parent && d.map == parent->map && !d.delete_sent) deletable.push_back(id);
      }
    }
    if (!parent) return Import();
    const std::string tag = Tag();
    PendingSave pending{
        changes ? "changes" : "edit", tag, "", parent->map, parent->id, std::nullopt, {}, {}};
    json body = json::object();
    if (!changes || rng_() % 2 == 0) {
      nav::Grid grid = Geometry();
      grid.cells() = parent->cells;
      json cells = json::array();
      const int n = 1 + static_cast<int>(rng_() % 12);
      const char* value = rng_() % 2 ? "occupied" : "free";
      for (int i = 0; i < n; ++i) {
        const nav::CellIndex c{static_cast<int>(rng_() % kWidth),
                               static_cast<int>(rng_() % kHeight)};
        cells.push_back({c.x, c.y});
        grid.at(c) = std::string(value) == "occupied" ? nav::kCellOccupied : nav::kCellFree;
      }
      body["parent"] = parent->id;
      body["note"] = tag;
      body["edits"] = json::array({{{"shape", "cells"}, {"value", value}, {"cells", cells}}});
      pending.cells = grid.cells();
    }
    if (changes) {
      json places = json::array();
      const int n = 1 + static_cast<int>(rng_() % 2);
      for (int i = 0; i < n; ++i) {
        const double x = 0.1 * static_cast<double>(rng_() % 10);
        const double y = 0.1 * static_cast<double>(rng_() % 10);
        const std::string name = tag + "/" + std::to_string(i);
        places.push_back({{"name", name}, {"pose", {{"x", x}, {"y", y}, {"yaw", 0.0}}}});
        pending.destinations.push_back({name, {x, y}});
      }
      body["destinations"] = places;
      if (auto victim = Pick(deletable); victim && rng_() % 2 == 0) {
        std::lock_guard<std::mutex> lock(m_.mutex);
        auto it = m_.destinations.find(*victim);
        if (it != m_.destinations.end() && !it->second.delete_sent) {
          it->second.delete_sent = true;
          body["delete_destinations"] = json::array({*victim});
          pending.deleted_destinations.push_back(*victim);
        }
      }
    }
    const std::string target =
        "/api/v1/maps/" + std::to_string(parent->map) + (changes ? "/changes" : "/versions");
    const HttpResponse r = Http(port_, "POST", target, token_, body.dump());
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) {
      m_.pending.push_back(pending);
      return false;
    }
    if (!r.ok()) {
      m_.unexpected.push_back("POST " + target + ": HTTP " + std::to_string(r.status) + " " +
                              r.body);
      for (auto id : pending.deleted_destinations) m_.destinations[id].delete_sent = false;
      return true;
    }
    const json j = r.Json();
    const json version = changes ? j.at("version") : j;
    if (pending.cells) {
      Version v = VersionFromJson(version, *pending.cells, life_);
      m_.versions[v.id] = v;
    }
    if (changes) {
      // Deleted first, as the server does: a new destination may get a deleted one's id.
      for (auto id : pending.deleted_destinations) m_.destinations.erase(id);
      for (const auto& d : j.at("destinations")) {
        const std::int64_t id = d.at("id").get<std::int64_t>();
        m_.destinations[id] = {id,
                               parent->map,
                               d.at("name").get<std::string>(),
                               d.at("pose").at("x").get<double>(),
                               d.at("pose").at("y").get<double>(),
                               false};
      }
    }
    ++m_.acknowledged;
    return true;
  }

  bool CreateMap() {
    const std::string name = "new-" + Tag();
    const HttpResponse r = Http(port_, "POST", "/api/v1/maps", token_, json{{"name", name}}.dump());
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) {
      m_.pending.push_back({"create", name, name, 0, std::nullopt, std::nullopt, {}, {}});
      return false;
    }
    if (r.status != 201) {
      m_.unexpected.push_back("create " + name + ": HTTP " + std::to_string(r.status) + " " +
                              r.body);
      return true;
    }
    const std::int64_t id = r.Json().at("id").get<std::int64_t>();
    m_.maps[id] = Map{id, name, false, false};
    ++m_.acknowledged;
    return true;
  }

  bool DeleteMap() {
    std::optional<std::int64_t> victim;
    std::string victim_name;
    {
      std::lock_guard<std::mutex> lock(m_.mutex);
      std::vector<std::int64_t> empty;
      for (const auto& [id, map] : m_.maps) {
        if (!map.imported && !map.delete_sent) empty.push_back(id);
      }
      victim = Pick(empty);
      if (victim) {
        m_.maps[*victim].delete_sent = true;
        victim_name = m_.maps[*victim].name;
      }
    }
    if (!victim) return CreateMap();
    const HttpResponse r = Http(port_, "DELETE", "/api/v1/maps/" + std::to_string(*victim), token_);
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) {
      m_.pending_map_deletes.push_back(*victim);
      return false;
    }
    if (!r.ok()) {
      m_.unexpected.push_back("delete map: HTTP " + std::to_string(r.status) + " " + r.body);
      m_.maps[*victim].delete_sent = false;
      return true;
    }
    // SQLite reuses a deleted row's id: another client's new map may hold it already.
    auto it = m_.maps.find(*victim);
    if (it != m_.maps.end() && it->second.name == victim_name) m_.maps.erase(it);
    ++m_.acknowledged;
    return true;
  }

  bool Approve() {
    std::optional<std::int64_t> id;
    std::int64_t map = 0;
    {
      std::lock_guard<std::mutex> lock(m_.mutex);
      std::vector<std::int64_t> open;
      for (const auto& [vid, v] : m_.versions) {
        if (!v.approved && !v.approve_sent) open.push_back(vid);
      }
      id = Pick(open);
      if (id) {
        m_.versions[*id].approve_sent = true;
        map = m_.versions[*id].map;
      }
    }
    if (!id) return Import();
    const std::string target =
        "/api/v1/maps/" + std::to_string(map) + "/versions/" + std::to_string(*id) + "/approve";
    const HttpResponse r = Http(port_, "POST", target, token_);
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) return false;  // approve_sent stays: resolved from the database
    m_.versions[*id].approve_sent = false;
    if (!r.ok()) {
      m_.unexpected.push_back("POST " + target + ": HTTP " + std::to_string(r.status) + " " +
                              r.body);
      return true;
    }
    m_.versions[*id].approved = true;
    ++m_.acknowledged;
    return true;
  }

  bool Activate() {
    std::optional<std::int64_t> id;
    std::int64_t map = 0;
    {
      std::lock_guard<std::mutex> lock(m_.mutex);
      std::vector<std::int64_t> approved;
      for (const auto& [vid, v] : m_.versions) {
        if (v.approved) approved.push_back(vid);
      }
      id = Pick(approved);
      if (id) {
        map = m_.versions[*id].map;
        m_.activate_sent = *id;
      }
    }
    if (!id) return Approve();
    const std::string target =
        "/api/v1/maps/" + std::to_string(map) + "/versions/" + std::to_string(*id) + "/activate";
    const HttpResponse r = Http(port_, "POST", target, token_);
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (r.status == 0) return false;  // activate_sent stays: resolved from the database
    m_.activate_sent.reset();
    if (!r.ok()) {
      m_.unexpected.push_back("POST " + target + ": HTTP " + std::to_string(r.status) + " " +
                              r.body);
      return true;
    }
    m_.active = *id;
    ++m_.acknowledged;
    return true;
  }

  Model& m_;
  const int index_;
  const int life_;
  const int port_;
  const std::string token_;
  std::mt19937 rng_;
  int counter_ = 0;
};

// The database as the dead server left it, read with SQLite's C API from a copy of its files:
// after a kill the WAL's index needs recovering, which a read-only connection cannot do (it
// may then miss the last committed transactions, which the restarted server does recover),
// and the next start must find the originals exactly as the kill left them.
struct Row {
  std::int64_t map = 0, number = 0;
  std::optional<std::int64_t> parent;
  std::string source, note, created_utc;
  std::int64_t png_bytes = 0;
  bool approved = false;
  std::vector<std::int8_t> cells;
};
struct DiskState {
  std::map<std::int64_t, Row> versions;
  std::map<std::int64_t, std::pair<std::string, std::int64_t>> maps;  // name, version count
  std::map<std::int64_t, Destination> destinations;
  std::optional<std::int64_t> active;
};

class Db {
 public:
  explicit Db(const std::string& path) {
    ok_ = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK;
  }
  ~Db() { sqlite3_close_v2(db_); }
  bool ok() const { return ok_; }
  std::string error() const { return db_ ? sqlite3_errmsg(db_) : "no memory"; }
  // Runs a query; `row` is called for each row.
  template <typename F>
  bool Query(const char* sql, F row) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr) != SQLITE_OK) return false;
    int rc;
    while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) row(stmt);
    sqlite3_finalize(stmt);
    return rc == SQLITE_DONE;
  }

 private:
  sqlite3* db_ = nullptr;
  bool ok_ = false;
};

std::string Text(sqlite3_stmt* s, int col) {
  const auto* p = sqlite3_column_text(s, col);
  return p ? reinterpret_cast<const char*>(p) : "";
}

class KillTest : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::path(::testing::TempDir()) / "durability_kill";
    fs::remove_all(work_);
    fs::create_directories(work_);
    data_ = work_ / "data";
    options_.data_dir = data_.string();
    options_.config_path = WriteTestConfig((work_ / "config.json").string());
    options_.world = std::string(AUTOCHAIR_SOURCE_DIR) + "/tests/e2e/e2e_world.json";
    options_.log_path = (work_ / "autochaird.log").string();
  }
  void TearDown() override {
    server_.Stop(SIGKILL);
    if (!HasFailure()) fs::remove_all(work_);
  }

  // The database after a kill: its integrity, every row whole, the folder clean.
  void ReadDisk(DiskState& disk) {
    for (const auto& entry : fs::directory_iterator(data_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "autochair.db" || name == "autochair.db-wal" ||
                  name == "autochair.db-shm")
          << "stray file in the data folder: " << name;
    }
    const fs::path copy = work_ / "check";
    fs::remove_all(copy);
    fs::create_directories(copy);
    for (const char* name : {"autochair.db", "autochair.db-wal", "autochair.db-shm"}) {
      if (fs::exists(data_ / name)) fs::copy_file(data_ / name, copy / name);
    }
    Db db((copy / "autochair.db").string());
    ASSERT_TRUE(db.ok()) << db.error();
    std::vector<std::string> integrity;
    ASSERT_TRUE(db.Query("PRAGMA integrity_check",
                         [&](sqlite3_stmt* s) { integrity.push_back(Text(s, 0)); }));
    ASSERT_EQ(integrity, std::vector<std::string>{"ok"});
    int fk_violations = 0;
    ASSERT_TRUE(db.Query("PRAGMA foreign_key_check", [&](sqlite3_stmt*) { ++fk_violations; }));
    EXPECT_EQ(fk_violations, 0);
    ASSERT_TRUE(db.Query(
        "SELECT id, map_id, number, parent_id, source, note, width, height, resolution, "
        "origin_x, origin_y, grid_png, created_utc, approved_utc FROM map_versions",
        [&](sqlite3_stmt* s) {
          Row row;
          const std::int64_t id = sqlite3_column_int64(s, 0);
          row.map = sqlite3_column_int64(s, 1);
          row.number = sqlite3_column_int64(s, 2);
          if (sqlite3_column_type(s, 3) != SQLITE_NULL) row.parent = sqlite3_column_int64(s, 3);
          row.source = Text(s, 4);
          row.note = Text(s, 5);
          const std::string png(static_cast<const char*>(sqlite3_column_blob(s, 11)),
                                static_cast<std::size_t>(sqlite3_column_bytes(s, 11)));
          row.png_bytes = static_cast<std::int64_t>(png.size());
          row.created_utc = Text(s, 12);
          row.approved = sqlite3_column_type(s, 13) != SQLITE_NULL;
          auto grid =
              maps::DecodeGridPng(png, {sqlite3_column_double(s, 9), sqlite3_column_double(s, 10)},
                                  sqlite3_column_double(s, 8));
          EXPECT_TRUE(grid.ok()) << "version " << id << " has no readable grid";
          if (grid.ok()) {
            EXPECT_EQ(grid->width(), sqlite3_column_int(s, 6)) << "version " << id;
            EXPECT_EQ(grid->height(), sqlite3_column_int(s, 7)) << "version " << id;
            row.cells = grid->cells();
          }
          disk.versions[id] = row;
        }));
    ASSERT_TRUE(
        db.Query("SELECT m.id, m.name, (SELECT count(*) FROM map_versions v WHERE v.map_id = m.id) "
                 "FROM maps m",
                 [&](sqlite3_stmt* s) {
                   disk.maps[sqlite3_column_int64(s, 0)] = {Text(s, 1), sqlite3_column_int64(s, 2)};
                 }));
    ASSERT_TRUE(db.Query("SELECT id, map_id, name, x, y FROM destinations", [&](sqlite3_stmt* s) {
      const std::int64_t id = sqlite3_column_int64(s, 0);
      disk.destinations[id] = {id,
                               sqlite3_column_int64(s, 1),
                               Text(s, 2),
                               sqlite3_column_double(s, 3),
                               sqlite3_column_double(s, 4),
                               false};
    }));
    ASSERT_TRUE(db.Query("SELECT version_id FROM active_map",
                         [&](sqlite3_stmt* s) { disk.active = sqlite3_column_int64(s, 0); }));
    // An import is one transaction: never a map of an import without its version.
    for (const auto& [id, map] : disk.maps) {
      if (map.first.rfind("imp-", 0) == 0) {
        EXPECT_GT(map.second, 0) << "map " << map.first << " of an import has no version";
      }
    }
  }

  // Compares the disk with what was acknowledged, then settles every write in doubt from what
  // the disk shows (after checking it landed whole or not at all).
  void CheckAndSettle(const DiskState& disk, int life) {
    std::lock_guard<std::mutex> lock(model_.mutex);
    for (const auto& [id, v] : model_.versions) {
      auto it = disk.versions.find(id);
      if (it == disk.versions.end()) {
        ADD_FAILURE() << "acknowledged version " << id << " (" << v.note << ") is gone";
        continue;
      }
      const Row& row = it->second;
      EXPECT_EQ(row.map, v.map) << id;
      EXPECT_EQ(row.number, v.number) << id;
      EXPECT_EQ(row.parent, v.parent) << id;
      EXPECT_EQ(row.source, v.source) << id;
      EXPECT_EQ(row.note, v.note) << id;
      EXPECT_EQ(row.created_utc, v.created_utc) << id;
      EXPECT_EQ(row.png_bytes, v.png_bytes) << id;
      EXPECT_EQ(Checksum(row.cells), Checksum(v.cells)) << "content of version " << id;
      if (v.approved) EXPECT_TRUE(row.approved) << "approval of version " << id << " lost";
    }
    for (const auto& [id, map] : model_.maps) {
      auto it = disk.maps.find(id);
      if (map.delete_sent) continue;
      ASSERT_TRUE(it != disk.maps.end()) << "acknowledged map " << map.name << " is gone";
      EXPECT_EQ(it->second.first, map.name);
    }
    for (const auto& [id, d] : model_.destinations) {
      if (d.delete_sent) continue;
      auto it = disk.destinations.find(id);
      ASSERT_TRUE(it != disk.destinations.end()) << "acknowledged destination " << d.name;
      EXPECT_EQ(it->second.name, d.name);
      EXPECT_DOUBLE_EQ(it->second.x, d.x);
      EXPECT_DOUBLE_EQ(it->second.y, d.y);
    }
    // The active version: the last acknowledged one, or the one in flight at the kill.
    std::set<std::optional<std::int64_t>> allowed = {model_.active};
    if (model_.activate_sent) allowed.insert(model_.activate_sent);
    EXPECT_TRUE(allowed.count(disk.active)) << "active version " << disk.active.value_or(-1);
    model_.active = disk.active;
    model_.activate_sent.reset();

    // Writes in doubt: whole or nothing, then known.
    auto version_with_note = [&](const std::string& note) -> std::optional<std::int64_t> {
      for (const auto& [id, row] : disk.versions) {
        if (row.note == note) return id;
      }
      return std::nullopt;
    };
    auto destination_named = [&](const std::string& name) -> std::optional<std::int64_t> {
      for (const auto& [id, d] : disk.destinations) {
        if (d.name == name) return id;
      }
      return std::nullopt;
    };
    for (const PendingSave& p : model_.pending) {
      if (p.kind == "create") {
        for (const auto& [id, map] : disk.maps) {
          if (map.first == p.tag) model_.maps[id] = Map{id, p.tag, false, false};
        }
        continue;
      }
      int parts = 0, landed = 0;
      const auto vid = p.cells ? version_with_note(p.tag) : std::nullopt;
      if (p.cells) {
        ++parts;
        landed += vid.has_value();
      }
      for (const auto& [name, xy] : p.destinations) {
        ++parts;
        landed += destination_named(name).has_value();
      }
      // A deleted destination's id may be reused by one the same save adds: compare names.
      auto still_there = [&](std::int64_t id) {
        auto on_disk = disk.destinations.find(id);
        return on_disk != disk.destinations.end() &&
               on_disk->second.name == model_.destinations.at(id).name;
      };
      for (auto id : p.deleted_destinations) {
        ++parts;
        landed += !still_there(id);
      }
      EXPECT_TRUE(landed == 0 || landed == parts)
          << p.kind << " " << p.tag << ": " << landed << " of " << parts << " parts landed";
      ++(landed ? stats_.landed : stats_.lost);
      if (vid) {
        const Row& row = disk.versions.at(*vid);
        EXPECT_EQ(Checksum(row.cells), Checksum(*p.cells)) << "content of " << p.tag;
        Version v;
        v.id = *vid;
        v.map = row.map;
        v.number = row.number;
        v.parent = row.parent;
        v.source = row.source;
        v.note = row.note;
        v.created_utc = row.created_utc;
        v.png_bytes = row.png_bytes;
        v.approved = row.approved;
        v.cells = row.cells;
        v.life = life;
        model_.versions[v.id] = v;
        if (p.kind == "import" && !model_.maps.count(row.map)) {
          model_.maps[row.map] = Map{row.map, p.map_name, true, false};
        }
      }
      for (auto id : p.deleted_destinations) {
        if (still_there(id)) {
          model_.destinations[id].delete_sent = false;
        } else {
          model_.destinations.erase(id);
        }
      }
      for (const auto& [name, xy] : p.destinations) {
        if (auto id = destination_named(name)) model_.destinations[*id] = disk.destinations.at(*id);
      }
    }
    model_.pending.clear();
    for (auto id : model_.pending_map_deletes) {
      if (!disk.maps.count(id)) {
        model_.maps.erase(id);
        ++stats_.landed;
      } else {
        model_.maps[id].delete_sent = false;
        ++stats_.lost;
      }
    }
    model_.pending_map_deletes.clear();
    for (auto& [id, v] : model_.versions) {
      if (v.approve_sent) {
        v.approve_sent = false;
        v.approved = disk.versions.count(id) && disk.versions.at(id).approved;
      }
    }
    // Now the model is the whole truth: nothing on disk it does not know.
    for (const auto& [id, row] : disk.versions) {
      EXPECT_TRUE(model_.versions.count(id))
          << "version " << id << " (" << row.note << ") was never asked for";
    }
    for (const auto& [id, map] : disk.maps) {
      EXPECT_TRUE(model_.maps.count(id)) << "map " << map.first << " was never asked for";
    }
    for (const auto& [id, d] : disk.destinations) {
      EXPECT_TRUE(model_.destinations.count(id)) << "destination " << d.name;
    }
  }

  // After a restart the API shows exactly the model; content is exported for the versions
  // written in the last life and a few others (all of them with `all`).
  void CheckApi(int life, bool all, std::mt19937& rng) {
    const int port = server_.port();
    std::lock_guard<std::mutex> lock(model_.mutex);
    const HttpResponse list = Http(port, "GET", "/api/v1/maps", token_);
    ASSERT_EQ(list.status, 200) << list.body;
    std::map<std::int64_t, std::string> listed;
    for (const auto& m : list.Json())
      listed[m.at("id").get<std::int64_t>()] = m.at("name").get<std::string>();
    std::map<std::int64_t, std::string> expected;
    for (const auto& [id, map] : model_.maps) expected[id] = map.name;
    EXPECT_EQ(listed, expected);
    for (const auto& [map_id, map] : model_.maps) {
      const std::string base = "/api/v1/maps/" + std::to_string(map_id);
      const HttpResponse versions = Http(port, "GET", base + "/versions", token_);
      ASSERT_EQ(versions.status, 200) << versions.body;
      std::set<std::int64_t> seen;
      for (const auto& j : versions.Json()) {
        const Version got = VersionFromJson(j, {}, life);
        seen.insert(got.id);
        auto it = model_.versions.find(got.id);
        ASSERT_TRUE(it != model_.versions.end()) << "API lists unknown version " << got.id;
        const Version& want = it->second;
        EXPECT_EQ(got.map, want.map);
        EXPECT_EQ(got.number, want.number);
        EXPECT_EQ(got.parent, want.parent);
        EXPECT_EQ(got.note, want.note);
        EXPECT_EQ(got.created_utc, want.created_utc);
        EXPECT_EQ(got.png_bytes, want.png_bytes);
        EXPECT_EQ(got.approved, want.approved) << "version " << got.id;
      }
      for (const auto& [id, v] : model_.versions) {
        if (v.map == map_id) EXPECT_TRUE(seen.count(id)) << "API lacks version " << id;
      }
      if (!map.imported) continue;
      const HttpResponse places = Http(port, "GET", base + "/destinations", token_);
      ASSERT_EQ(places.status, 200) << places.body;
      std::map<std::int64_t, std::string> got, want;
      for (const auto& d : places.Json())
        got[d.at("id").get<std::int64_t>()] = d.at("name").get<std::string>();
      for (const auto& [id, d] : model_.destinations) {
        if (d.map == map_id) want[id] = d.name;
      }
      EXPECT_EQ(got, want) << "destinations of map " << map_id;
    }
    const HttpResponse active = Http(port, "GET", "/api/v1/maps/active", token_);
    ASSERT_EQ(active.status, 200);
    const json a = active.Json();
    EXPECT_EQ(a.is_null() ? std::optional<std::int64_t>() : a.at("id").get<std::int64_t>(),
              model_.active);
    // Content, as the API exports it.
    std::vector<std::int64_t> others;
    for (const auto& [id, v] : model_.versions) {
      if (all || v.life >= life - 1) {
        CheckExport(v);
      } else {
        others.push_back(id);
      }
    }
    for (int i = 0; i < 6 && !others.empty(); ++i) {
      CheckExport(model_.versions.at(others[rng() % others.size()]));
    }
  }

  void CheckExport(const Version& v) {
    const HttpResponse r = Http(server_.port(), "GET",
                                "/api/v1/maps/" + std::to_string(v.map) + "/versions/" +
                                    std::to_string(v.id) + "/export/map.pgm?mode=raw",
                                token_);
    ASSERT_EQ(r.status, 200) << r.body;
    auto cells = CellsFromRawPgm(r.body, Geometry());
    ASSERT_TRUE(cells.ok()) << cells.status().ToString();
    EXPECT_EQ(Checksum(*cells), Checksum(v.cells)) << "exported content of version " << v.id;
    ++stats_.exports;
  }

  struct Stats {
    int landed = 0;  // writes in doubt at a kill that had landed
    int lost = 0;    // ... that had not
    int exports = 0;
  } stats_;
  fs::path work_, data_;
  ServerProcess::Options options_;
  ServerProcess server_;
  std::string token_;
  Model model_;
};

TEST_F(KillTest, AcknowledgedMapWritesSurviveEverySigkill) {
  if (!fs::exists(ServerBinary())) GTEST_SKIP() << "no " << ServerBinary();
  const auto start = std::chrono::steady_clock::now();
  auto token = CreateOperatorToken(data_.string());
  ASSERT_TRUE(token.ok()) << token.status().ToString();
  token_ = *token;
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> delay_ms(0, kMaxKillDelayMs);
  int kills = 0;
  for (int life = 0; life <= kKills; ++life) {
    auto started = server_.Start(options_);
    ASSERT_TRUE(started.ok()) << "life " << life << ": " << started.ToString();
    CheckApi(life, life == kKills, rng);
    if (HasFatalFailure()) return;
    if (life == kKills) break;
    if (life % 20 == 0) {
      std::lock_guard<std::mutex> lock(model_.mutex);
      std::printf("life %d: %zu versions, %zu maps so far\n", life, model_.versions.size(),
                  model_.maps.size());
      std::fflush(stdout);
    }
    std::atomic<bool> stop{false};
    std::vector<std::thread> clients;
    for (int c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] { Client(model_, c, life, server_.port(), token_).Run(stop); });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const int status = server_.Stop(SIGKILL);
    ++kills;
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "life " << life << ": the server had already ended, wait status " << status;
    stop = true;
    for (auto& t : clients) t.join();
    DiskState disk;
    ReadDisk(disk);
    if (HasFatalFailure()) return;
    CheckAndSettle(disk, life + 1);
    if (HasFatalFailure()) return;
  }
  const int exit_status = server_.Stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0) << exit_status;
  {
    std::lock_guard<std::mutex> lock(model_.mutex);
    for (const auto& u : model_.unexpected) ADD_FAILURE() << "unexpected answer: " << u;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "%d SIGKILLs in %.1f s: %d writes acknowledged, %zu versions, %zu maps; at the kills "
        "%d writes in doubt had landed and %d had not; %d exports compared\n",
        kills, seconds, model_.acknowledged, model_.versions.size(), model_.maps.size(),
        stats_.landed, stats_.lost, stats_.exports);
    EXPECT_GE(kills, 100);
    // The test means something only if the kills hit writes and most writes got through.
    EXPECT_GT(model_.acknowledged, kKills);
    EXPECT_GT(stats_.landed + stats_.lost, kKills / 4);
  }
}

}  // namespace
}  // namespace autochair::durability
