#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "maps/database.h"
#include "nav/core/grid.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"

namespace autochair::maps {

// Error codes of the stores (the HTTP edge maps them): not_found, already_exists (a unique
// name), conflict (the operation does not fit the current state), invalid_argument (a bad
// value), storage_full and storage_read_only (the data folder's disk is full or cannot be
// written; the message names the database file), storage_error (SQLite failed otherwise).

struct MapInfo {
  std::int64_t id = 0;
  std::string name;
  std::string created_utc;
  std::string created_by;
  std::int64_t versions = 0;              // how many versions it has
  std::optional<std::int64_t> latest_id;  // id of its newest version
};

struct MapVersionInfo {
  std::int64_t id = 0;  // unique over all maps
  std::int64_t map_id = 0;
  std::int64_t number = 0;  // 1, 2, ... within the map
  std::optional<std::int64_t> parent_id;
  std::string source;  // "slam", "import" or "edit"
  std::string author;
  std::string note;
  int width = 0;
  int height = 0;
  double resolution = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  std::string created_utc;
  std::optional<std::string> approved_utc;
  std::optional<std::string> approved_by;
  std::size_t png_bytes = 0;
};

struct DestinationRecord {
  std::int64_t id = 0;
  std::int64_t map_id = 0;
  std::string name;
  nav::Pose2 pose;
};

struct ZoneRecord {
  std::int64_t id = 0;
  std::int64_t map_id = 0;
  std::string name;
  std::string kind;                      // "keep_out" or "slow"
  double speed_limit = 0.0;              // slow zones, m/s (> 0)
  std::vector<Eigen::Vector2d> polygon;  // map frame, m, at least 3 corners
};

struct GoalRecord {
  std::int64_t id = 0;
  std::string created_utc;
  std::string author;
  std::string spec;   // JSON text of the request
  std::string state;  // active, arrived, failed, cancelled, stopped, superseded
  std::optional<std::string> finished_utc;
  std::string failure_code;
  std::string failure_message;
};

struct AuditEntry {
  std::int64_t id = 0;
  std::string time_utc;
  std::string actor;
  std::string action;
  std::string detail;  // JSON text
};

// One save of the map editor: an optional new version (an edited grid) and changes to the
// map's destinations and zones. MapStore::ApplyChanges writes all of it or none of it.
struct MapChanges {
  struct NewVersion {
    nav::Grid grid;
    std::int64_t parent_id = 0;  // a version of the same map
    std::string note;
  };
  std::optional<NewVersion> version;
  std::vector<std::int64_t> deleted_destinations;  // applied first, so a name can be reused
  std::vector<std::int64_t> deleted_zones;
  std::vector<DestinationRecord> destinations;  // id 0 adds one, else replaces that one
  std::vector<ZoneRecord> zones;                // the same
};

struct AppliedMapChanges {
  std::optional<MapVersionInfo> version;
  std::vector<DestinationRecord> destinations;  // as saved (with their new ids), in order
  std::vector<ZoneRecord> zones;
};

// The grid as stored: an 8-bit grey PNG whose pixel is the cell's int8 value as a byte
// (lossless for every value).
nav::Result<std::string> EncodeGridPng(const nav::Grid& grid);
nav::Result<nav::Grid> DecodeGridPng(const std::string& png, const Eigen::Vector2d& origin,
                                     double resolution);

// Maps, their immutable versions, destinations, zones, goals and the audit log, on the
// database. Safe to call from any thread.
class MapStore {
 public:
  explicit MapStore(Database& db) : db_(db) {}

  nav::Result<MapInfo> CreateMap(const std::string& name, const std::string& actor);
  nav::Result<std::vector<MapInfo>> ListMaps() const;
  nav::Result<MapInfo> GetMap(std::int64_t map_id) const;
  // Deletes a map with its versions, destinations and zones; refused while it is active.
  nav::Status DeleteMap(std::int64_t map_id, const std::string& actor);

  // Adds the next version of a map. A parent must be a version of the same map.
  nav::Result<MapVersionInfo> AddVersion(std::int64_t map_id, const nav::Grid& grid,
                                         const std::string& source, const std::string& author,
                                         std::optional<std::int64_t> parent_id,
                                         const std::string& note);
  // Stores an imported grid as the next version of the map named `name`, creating the map
  // when there is none, in one transaction: a failure (or a crash) leaves neither a new map
  // nor a version, and two imports of a new name cannot both try to create it.
  nav::Result<MapVersionInfo> ImportVersion(const std::string& name, const nav::Grid& grid,
                                            const std::string& author, const std::string& note);
  nav::Result<std::vector<MapVersionInfo>> ListVersions(std::int64_t map_id) const;
  nav::Result<MapVersionInfo> GetVersion(std::int64_t map_id, std::int64_t version_id) const;
  nav::Result<nav::Grid> LoadGrid(std::int64_t version_id) const;
  nav::Result<std::string> LoadGridPng(std::int64_t version_id) const;
  // Approving twice is a conflict.
  nav::Status Approve(std::int64_t map_id, std::int64_t version_id, const std::string& actor);
  // Makes an approved version the one the chair navigates on (conflict when not approved).
  nav::Status Activate(std::int64_t map_id, std::int64_t version_id, const std::string& actor);
  // The active version, if any.
  nav::Result<std::optional<MapVersionInfo>> ActiveVersion() const;

  nav::Result<std::vector<DestinationRecord>> ListDestinations(std::int64_t map_id) const;
  nav::Result<DestinationRecord> GetDestination(std::int64_t map_id, std::int64_t id) const;
  // Inserts (id 0) or replaces (id != 0) a destination; names are unique per map.
  nav::Result<DestinationRecord> PutDestination(const DestinationRecord& d,
                                                const std::string& actor);
  nav::Status DeleteDestination(std::int64_t map_id, std::int64_t id, const std::string& actor);

  nav::Result<std::vector<ZoneRecord>> ListZones(std::int64_t map_id) const;
  nav::Result<ZoneRecord> GetZone(std::int64_t map_id, std::int64_t id) const;
  nav::Result<ZoneRecord> PutZone(const ZoneRecord& z, const std::string& actor);
  nav::Status DeleteZone(std::int64_t map_id, std::int64_t id, const std::string& actor);

  // Applies a save in one transaction: any failure (a bad zone, a taken name, an unknown id)
  // rolls everything back, and its message names the item, e.g. "zones[1]: ...".
  nav::Result<AppliedMapChanges> ApplyChanges(std::int64_t map_id, const MapChanges& changes,
                                              const std::string& actor);

  // Records a new goal; the previous active one becomes superseded.
  nav::Result<GoalRecord> AddGoal(const std::string& spec_json, const std::string& author);
  nav::Result<GoalRecord> GetGoal(std::int64_t id) const;
  nav::Result<std::vector<GoalRecord>> ListGoals(int limit) const;
  nav::Result<std::optional<GoalRecord>> ActiveGoal() const;
  // Ends the active goal (no effect without one).
  nav::Status FinishActiveGoal(const std::string& state, const std::string& failure_code,
                               const std::string& failure_message);

  nav::Status Audit(const std::string& actor, const std::string& action,
                    const std::string& detail_json);
  nav::Result<std::vector<AuditEntry>> ListAudit(int limit) const;

  // A trivial query: is the database answering? (the readiness check)
  nav::Status Ping() const;

 private:
  nav::Status AuditLocked(const std::string& actor, const std::string& action,
                          const std::string& detail_json);
  nav::Result<MapVersionInfo> GetVersionLocked(std::int64_t version_id) const;
  nav::Result<MapInfo> CreateMapLocked(const std::string& name, const std::string& actor);
  // The operations themselves, with the database mutex held (and checks done by the caller).
  nav::Status MapExistsLocked(std::int64_t map_id) const;
  nav::Result<MapVersionInfo> AddVersionLocked(std::int64_t map_id, const nav::Grid& grid,
                                               const std::string& png, const std::string& source,
                                               const std::string& author,
                                               std::optional<std::int64_t> parent_id,
                                               const std::string& note);
  nav::Result<DestinationRecord> PutDestinationLocked(const DestinationRecord& d,
                                                      const std::string& actor);
  nav::Status DeleteDestinationLocked(std::int64_t map_id, std::int64_t id,
                                      const std::string& actor);
  nav::Result<ZoneRecord> PutZoneLocked(const ZoneRecord& z, const std::string& actor);
  nav::Status DeleteZoneLocked(std::int64_t map_id, std::int64_t id, const std::string& actor);

  Database& db_;
};

// Validates a zone (kind, speed, polygon) and a destination name: invalid_argument naming the
// field.
nav::Status ValidateZone(const ZoneRecord& z);
nav::Status ValidateName(const std::string& name, const std::string& field);

}  // namespace autochair::maps
