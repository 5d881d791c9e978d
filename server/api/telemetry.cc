#include "server/api/telemetry.h"

#include <cmath>

#include "maps/gray_image.h"
#include "nav/executive/navigator.h"

namespace autochair::server::api {
namespace {

double Seconds(nav::Time t) { return nav::ToSeconds(t.time_since_epoch()); }

nlohmann::json Envelope(const Snapshot& s) {
  return {{"t", Seconds(s.state.now)}, {"tick", s.state.tick}};
}

// A localization older than this is not trusted (the navigator's default timeout), s.
constexpr double kLocalizationStaleS = 2.0;

std::string TilePng(const nav::costmap::Costmap& map, int x0, int y0, int w, int h) {
  maps::GrayImage image;
  image.width = w;
  image.height = h;
  image.pixels.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) image.pixels[y * w + x] = map.at({x0 + x, y0 + y});
  }
  auto png = maps::EncodePng(image);
  return png.ok() ? *png : std::string();
}

nlohmann::json GeometryJson(const nav::GridGeometry& g) {
  return {{"width", g.width()},
          {"height", g.height()},
          {"resolution", g.resolution()},
          {"origin", {g.origin().x(), g.origin().y()}}};
}

}  // namespace

nlohmann::json PoseJson(const nav::Pose2& pose) {
  return {{"x", pose.x()}, {"y", pose.y()}, {"yaw", pose.yaw()}};
}

std::vector<std::pair<std::string, std::string>> Faults(const Snapshot& snapshot) {
  const RuntimeState& s = snapshot.state;
  std::vector<std::pair<std::string, std::string>> out;
  if (s.estop_latched) out.emplace_back("estop_latched", s.estop_reason);
  if (!s.camera_status.connected) out.emplace_back("camera_disconnected", s.camera_status.detail);
  if (!s.drive_status.connected) out.emplace_back("drive_disconnected", s.drive_status.detail);
  if (!s.drive_status.faults.empty()) out.emplace_back("drive_fault", s.drive_status.detail);
  if (!s.map_T_odom || nav::ToSeconds(s.now - s.map_T_odom->stamp) > kLocalizationStaleS) {
    out.emplace_back("not_localized", "the chair does not know where it is on the map");
  }
  if (s.tick > 0 && !s.nav.costmaps_current) {
    out.emplace_back("costmaps_stale", "obstacle data is too old to drive on");
  }
  return out;
}

nlohmann::json PoseMessage(const Snapshot& snapshot) {
  const RuntimeState& s = snapshot.state;
  nlohmann::json j = Envelope(snapshot);
  if (s.map_T_base) {
    j["pose"] = PoseJson(s.map_T_base->value);
    const double age = s.map_T_odom ? nav::ToSeconds(s.now - s.map_T_odom->stamp) : 1e9;
    // No covariance yet: confidence falls from 1 (just corrected) to 0 (stale).
    j["confidence"] = std::clamp(1.0 - age / kLocalizationStaleS, 0.0, 1.0);
  } else {
    j["pose"] = nullptr;
    j["confidence"] = 0.0;
  }
  if (s.odometry) {
    j["velocity"] = {{"linear", s.odometry->value.velocity.linear},
                     {"angular", s.odometry->value.velocity.angular}};
  }
  return j;
}

nlohmann::json GoalMessage(const Snapshot& snapshot) {
  const NavStatus& n = snapshot.state.nav;
  nlohmann::json j = Envelope(snapshot);
  j["mission"] = std::string(nav::executive::ToString(n.mission));
  j["active"] = nav::executive::IsActive(n.mission);
  j["goal"] = n.goal ? nlohmann::json{{"pose", PoseJson(n.goal->pose)}, {"name", n.goal->name}}
                     : nlohmann::json(nullptr);
  j["waypoints_left"] = n.waypoints_left;
  j["failure"] = n.failure.ok()
                     ? nlohmann::json(nullptr)
                     : nlohmann::json{{"code", n.failure.code()}, {"message", n.failure.message()}};
  return j;
}

nlohmann::json StatusJson(const Snapshot& snapshot) {
  const RuntimeState& s = snapshot.state;
  nlohmann::json j = GoalMessage(snapshot);
  j["mode"] = s.mode;
  j["estop"] = {{"latched", s.estop_latched}, {"reason", s.estop_reason}};
  const nlohmann::json pose = PoseMessage(snapshot);
  j["pose"] = pose["pose"];
  j["confidence"] = pose["confidence"];
  j["teleop"] = s.teleop_active;
  j["gate"] = {{"code", s.nav.gate_reason}, {"message", s.nav.gate_message}};
  j["control"] = s.nav.control_status;
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& [code, message] : Faults(snapshot)) {
    faults.push_back({{"code", code}, {"message", message}});
  }
  j["faults"] = faults;
  j["loop"] = {{"last_tick_ms", snapshot.loop.last_tick_ms},
               {"max_tick_ms", snapshot.loop.max_tick_ms},
               {"overruns", snapshot.loop.overruns}};
  return j;
}

nlohmann::json PathMessage(const Snapshot& snapshot) {
  nlohmann::json j = Envelope(snapshot);
  nlohmann::json poses = nlohmann::json::array();
  if (snapshot.state.nav.path) {
    for (const auto& p : *snapshot.state.nav.path) poses.push_back({p.x(), p.y(), p.yaw()});
  }
  j["poses"] = poses;  // [x, y, yaw] each: compact for long paths
  return j;
}

nlohmann::json ScanMessage(const Snapshot& snapshot) {
  nlohmann::json j = Envelope(snapshot);
  const auto& frame = snapshot.state.perception;
  if (!frame) {
    j["scan"] = nullptr;
    return j;
  }
  const auto& scan = frame->scan;
  nlohmann::json ranges = nlohmann::json::array();
  for (float r : scan.ranges) {
    if (std::isnan(r)) {
      ranges.push_back(nullptr);
    } else if (std::isinf(r)) {
      ranges.push_back(-1);
    } else {
      ranges.push_back(std::round(r * 1000.0f) / 1000.0f);
    }
  }
  j["scan"] = {{"stamp", Seconds(frame->stamp)},
               {"angle_min", scan.angle_min},
               {"angle_increment", scan.angle_increment},
               {"range_max", scan.range_max},
               {"ranges", ranges}};
  return j;
}

nlohmann::json DoorMessage(const Snapshot& snapshot) {
  nlohmann::json j = Envelope(snapshot);
  const DoorStatus& d = snapshot.state.nav.door;
  j["available"] = true;
  j["phase"] = d.phase;
  j["failure"] = d.failure;
  if (d.found) {
    j["door"] = {{"left", {d.left.x(), d.left.y()}},
                 {"right", {d.right.x(), d.right.y()}},
                 {"width_m", d.width_m},
                 {"confidence", d.confidence},
                 {"sightings", d.sightings}};
  } else {
    j["door"] = nullptr;
  }
  return j;
}

nlohmann::json ObstaclesMessage(const Snapshot& snapshot) {
  nlohmann::json j = Envelope(snapshot);
  const NavStatus& n = snapshot.state.nav;
  const auto cm = [](double v) { return std::round(v * 100.0) / 100.0; };
  nlohmann::json moving = nlohmann::json::array();
  for (const auto& m : n.moving_obstacles) {
    moving.push_back({{"x", cm(m.position.x())},
                      {"y", cm(m.position.y())},
                      {"vx", cm(m.velocity.x())},
                      {"vy", cm(m.velocity.y())},
                      {"radius", cm(m.radius)},
                      {"stamp", Seconds(m.stamp)}});
  }
  j["moving"] = moving;
  nlohmann::json points = nlohmann::json::array();
  std::size_t total = 0;
  if (n.obstacle_points) {
    total = n.obstacle_points->size();
    // Evenly thinned when there are too many: the picture stays, the message stays small.
    const std::size_t step = (total + kMaxObstaclePoints - 1) / kMaxObstaclePoints;
    for (std::size_t i = 0; i < total; i += step) {
      const Eigen::Vector2d& p = (*n.obstacle_points)[i];
      points.push_back({cm(p.x()), cm(p.y())});
    }
  }
  j["points"] = points;
  j["points_total"] = total;
  return j;
}

nlohmann::json EventsMessage(const Snapshot& snapshot, std::int64_t after_total) {
  nlohmann::json j = Envelope(snapshot);
  const NavStatus& n = snapshot.state.nav;
  nlohmann::json events = nlohmann::json::array();
  const std::int64_t first = n.events_total - static_cast<std::int64_t>(n.events.size());
  for (std::size_t i = 0; i < n.events.size(); ++i) {
    if (first + static_cast<std::int64_t>(i) < after_total) continue;
    const auto& e = n.events[i];
    events.push_back({{"t", Seconds(e.stamp)},
                      {"state", std::string(nav::executive::ToString(e.state))},
                      {"code", e.code},
                      {"message", e.message}});
  }
  j["events"] = events;
  j["total"] = n.events_total;
  return j;
}

std::string BinaryFrame(const nlohmann::json& header, const std::string& payload) {
  const std::string h = header.dump();
  std::string out;
  out.reserve(4 + h.size() + payload.size());
  const auto n = static_cast<std::uint32_t>(h.size());
  out += static_cast<char>(n >> 24);
  out += static_cast<char>((n >> 16) & 0xff);
  out += static_cast<char>((n >> 8) & 0xff);
  out += static_cast<char>(n & 0xff);
  out += h;
  out += payload;
  return out;
}

std::string CostmapFrame(const std::string& topic, const nav::costmap::Costmap& costmap,
                         std::uint64_t version) {
  nlohmann::json header = GeometryJson(costmap);
  header["topic"] = topic;
  header["version"] = version;
  header["encoding"] = "png";
  header["tile"] = {{"x", 0}, {"y", 0}, {"width", costmap.width()}, {"height", costmap.height()}};
  return BinaryFrame(header, TilePng(costmap, 0, 0, costmap.width(), costmap.height()));
}

std::vector<std::string> MapTiler::Changed(const nav::costmap::Costmap& map,
                                           std::uint64_t version) {
  std::vector<std::string> out;
  const bool fresh = !last_ || !last_->SameGeometry(map);
  const int tiles_x = (map.width() + tile_ - 1) / tile_;
  const int tiles_y = (map.height() + tile_ - 1) / tile_;
  if (fresh) frames_.assign(static_cast<std::size_t>(tiles_x) * tiles_y, std::string());
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      const int x0 = tx * tile_, y0 = ty * tile_;
      const int w = std::min(tile_, map.width() - x0), h = std::min(tile_, map.height() - y0);
      bool changed = fresh;
      for (int y = y0; y < y0 + h && !changed; ++y) {
        for (int x = x0; x < x0 + w && !changed; ++x) changed = last_->at({x, y}) != map.at({x, y});
      }
      if (!changed) continue;
      nlohmann::json header = GeometryJson(map);
      header["topic"] = "map";
      header["version"] = version;
      header["encoding"] = "png";
      header["tile"] = {{"x", x0}, {"y", y0}, {"width", w}, {"height", h}};
      std::string frame = BinaryFrame(header, TilePng(map, x0, y0, w, h));
      frames_[static_cast<std::size_t>(ty) * tiles_x + tx] = frame;
      out.push_back(std::move(frame));
    }
  }
  last_ = std::make_shared<const nav::costmap::Costmap>(map);
  return out;
}

std::vector<std::string> MapTiler::All() const { return frames_; }

}  // namespace autochair::server::api
