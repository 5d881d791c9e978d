#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nav/costmap/costmap.h"
#include "server/runtime/snapshot.h"

namespace autochair::server::api {

// Snapshot -> the API's JSON messages. Times are seconds on the stack's clock ("t"); poses are
// {x, y, yaw} in the map frame (m, rad).
nlohmann::json PoseJson(const nav::Pose2& pose);
nlohmann::json StatusJson(const Snapshot& snapshot);
nlohmann::json PoseMessage(const Snapshot& snapshot);
nlohmann::json PathMessage(const Snapshot& snapshot);
// Ranges in m: null where unknown, -1 where the beam saw nothing up to range_max.
nlohmann::json ScanMessage(const Snapshot& snapshot);
nlohmann::json GoalMessage(const Snapshot& snapshot);
nlohmann::json DoorMessage(const Snapshot& snapshot);
// What the chair avoids: the people (moving obstacles) the tracker follows, as discs with a
// velocity {x, y, vx, vy, radius} (map frame, m, m/s, at "stamp"), and the newest frame's
// obstacle points the map does not explain, [x, y] rounded to 1 cm, at most kMaxObstaclePoints.
inline constexpr std::size_t kMaxObstaclePoints = 2000;
nlohmann::json ObstaclesMessage(const Snapshot& snapshot);
// The navigator's events newer than `after_total` (events_total counts them all).
nlohmann::json EventsMessage(const Snapshot& snapshot, std::int64_t after_total);

// Faults that make the chair unable to drive (for status and readiness): code -> message.
std::vector<std::pair<std::string, std::string>> Faults(const Snapshot& snapshot);

// A binary WebSocket frame: a 4-byte big-endian length, a JSON header of that length, then
// the payload (here a PNG). The header says topic, geometry and encoding.
std::string BinaryFrame(const nlohmann::json& header, const std::string& payload);
// A costmap as one binary frame: 8-bit grey PNG of its costs (0 free .. 252 graded,
// 253 inscribed, 254 lethal, 255 unknown), bottom row first.
std::string CostmapFrame(const std::string& topic, const nav::costmap::Costmap& costmap,
                         std::uint64_t version);

// The map topic: the map split into square tiles, only those that changed since the last
// call are sent (all of them the first time, or after Reset). One binary frame per tile.
class MapTiler {
 public:
  explicit MapTiler(int tile_cells = 128) : tile_(tile_cells) {}
  std::vector<std::string> Changed(const nav::costmap::Costmap& map, std::uint64_t version);
  // Every tile of the newest map (for a client that just subscribed).
  std::vector<std::string> All() const;

 private:
  int tile_;
  std::shared_ptr<const nav::costmap::Costmap> last_;
  std::vector<std::string> frames_;  // the newest frame of every tile, row-major
};

}  // namespace autochair::server::api
