#include "server/api/map_edits.h"

#include <algorithm>
#include <cmath>

#include "nav/costmap/raytrace.h"
#include "nav/costmap/zone_layer.h"
#include "server/api/api_error.h"
#include "server/api/api_json.h"

namespace autochair::server::api {
namespace {

constexpr std::size_t kMaxOperations = 10000;
constexpr std::size_t kMaxPoints = 100000;

nav::Status Bad(std::size_t i, const std::string& why) {
  return nav::Status::Error("invalid_argument", "edits[" + std::to_string(i) + "]: " + why);
}

bool ReadPoint(const nlohmann::json& j, Eigen::Vector2d* p) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) return false;
  *p = {j[0].get<double>(), j[1].get<double>()};
  return std::isfinite(p->x()) && std::isfinite(p->y()) && std::abs(p->x()) < 1e6 &&
         std::abs(p->y()) < 1e6;
}

void Paint(nav::Grid& g, nav::CellIndex c, std::int8_t v) {
  if (g.Contains(c)) g.at(c) = v;
}

nav::Status ItemError(const std::string& list, std::size_t i, const nav::Status& s) {
  return nav::Status::Error(s.code(), list + "[" + std::to_string(i) + "]: " + s.message());
}

// A list of records, each with an optional positive "id" (0 when absent).
template <typename Record, typename From>
nav::Status ReadRecords(const nlohmann::json& body, const std::string& key, From from,
                        std::vector<Record>* out) {
  auto it = body.find(key);
  if (it == body.end()) return nav::Status::Ok();
  if (!it->is_array()) return BadRequest(key + " must be an array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    nlohmann::json item = (*it)[i];
    if (!item.is_object()) return ItemError(key, i, BadRequest("must be an object"));
    std::int64_t id = 0;
    if (item.contains("id")) {
      if (!item["id"].is_number_integer() || item["id"].get<std::int64_t>() <= 0) {
        return ItemError(key, i, BadRequest("id must be a positive integer"));
      }
      id = item["id"].get<std::int64_t>();
      item.erase("id");
    }
    nav::Result<Record> rec = from(item);
    if (!rec.ok()) return ItemError(key, i, rec.status());
    rec->id = id;
    out->push_back(*rec);
  }
  return nav::Status::Ok();
}

nav::Status ReadIds(const nlohmann::json& body, const std::string& key,
                    std::vector<std::int64_t>* out) {
  auto it = body.find(key);
  if (it == body.end()) return nav::Status::Ok();
  if (!it->is_array()) return BadRequest(key + " must be an array of ids");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto& id = (*it)[i];
    if (!id.is_number_integer() || id.get<std::int64_t>() <= 0) {
      return ItemError(key, i, BadRequest("must be a positive integer id"));
    }
    out->push_back(id.get<std::int64_t>());
  }
  return nav::Status::Ok();
}

}  // namespace

nav::Result<nav::Grid> ApplyMapEdits(const nav::Grid& parent, const nlohmann::json& edits) {
  if (!edits.is_array()) {
    return nav::Status::Error("invalid_argument", "edits must be an array of operations");
  }
  if (edits.size() > kMaxOperations) {
    return nav::Status::Error("invalid_argument", "more than 10000 edit operations");
  }
  nav::Grid g = parent;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const nlohmann::json& op = edits[i];
    if (!op.is_object()) return Bad(i, "an operation must be an object");
    const std::string value = op.value("value", "");
    std::int8_t v = 0;
    if (value == "free") {
      v = nav::kCellFree;
    } else if (value == "occupied") {
      v = nav::kCellOccupied;
    } else if (value == "unknown") {
      v = nav::kCellUnknown;
    } else {
      return Bad(i, "value must be \"free\", \"occupied\" or \"unknown\"");
    }
    const std::string shape = op.value("shape", "");
    if (shape == "cells") {
      const auto& cells = op.value("cells", nlohmann::json());
      if (!cells.is_array() || cells.size() > kMaxPoints) return Bad(i, "cells must be an array");
      for (const auto& c : cells) {
        if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() ||
            !c[1].is_number_integer()) {
          return Bad(i, "cells must be [col, row] integer pairs");
        }
        const nav::CellIndex cell{c[0].get<int>(), c[1].get<int>()};
        if (!g.Contains(cell)) return Bad(i, "cell outside the map");
        g.at(cell) = v;
      }
    } else if (shape == "line") {
      Eigen::Vector2d a, b;
      if (!ReadPoint(op.value("from", nlohmann::json()), &a) ||
          !ReadPoint(op.value("to", nlohmann::json()), &b)) {
        return Bad(i, "a line needs from and to as [x, y]");
      }
      const double width = op.value("width_m", 0.0);
      if (!(width >= 0 && width <= 5)) return Bad(i, "width_m must be within [0, 5]");
      // A wide line is several parallel thin ones, one cell apart.
      const Eigen::Vector2d d = b - a;
      const Eigen::Vector2d n =
          d.norm() > 0 ? Eigen::Vector2d(-d.y(), d.x()).normalized() : Eigen::Vector2d(0, 1);
      const int k = static_cast<int>(std::ceil(width / 2 / g.resolution()));
      for (int s = -k; s <= k; ++s) {
        const Eigen::Vector2d off = n * (s * g.resolution());
        nav::costmap::ForEachCellOnLine(g.WorldToCellUnchecked(a + off),
                                        g.WorldToCellUnchecked(b + off), [&](nav::CellIndex c) {
                                          Paint(g, c, v);
                                          return true;
                                        });
      }
    } else if (shape == "rectangle") {
      Eigen::Vector2d lo, hi;
      if (!ReadPoint(op.value("min", nlohmann::json()), &lo) ||
          !ReadPoint(op.value("max", nlohmann::json()), &hi)) {
        return Bad(i, "a rectangle needs min and max as [x, y]");
      }
      const nav::CellIndex c0 = g.WorldToCellUnchecked(lo.cwiseMin(hi));
      const nav::CellIndex c1 = g.WorldToCellUnchecked(lo.cwiseMax(hi));
      for (int y = std::max(0, c0.y); y <= std::min(g.height() - 1, c1.y); ++y) {
        for (int x = std::max(0, c0.x); x <= std::min(g.width() - 1, c1.x); ++x) g.at({x, y}) = v;
      }
    } else if (shape == "polygon") {
      const auto& pts = op.value("points", nlohmann::json());
      std::vector<Eigen::Vector2d> polygon;
      if (!pts.is_array() || pts.size() < 3 || pts.size() > kMaxPoints) {
        return Bad(i, "a polygon needs at least 3 points");
      }
      for (const auto& p : pts) {
        Eigen::Vector2d q;
        if (!ReadPoint(p, &q)) return Bad(i, "polygon points must be [x, y]");
        polygon.push_back(q);
      }
      Eigen::Vector2d lo = polygon[0], hi = polygon[0];
      for (const auto& p : polygon) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const nav::CellIndex c0 = g.WorldToCellUnchecked(lo), c1 = g.WorldToCellUnchecked(hi);
      for (int y = std::max(0, c0.y); y <= std::min(g.height() - 1, c1.y); ++y) {
        for (int x = std::max(0, c0.x); x <= std::min(g.width() - 1, c1.x); ++x) {
          if (nav::costmap::PolygonContains(polygon, g.CellCenter({x, y}))) g.at({x, y}) = v;
        }
      }
    } else {
      return Bad(i, "shape must be cells, line, rectangle or polygon");
    }
  }
  return g;
}

nav::Result<maps::DestinationRecord> DestinationFromJson(const nlohmann::json& j) {
  if (auto s = OnlyKeys(j, {"name", "pose"}); !s.ok()) return s;
  auto name = StringField(j, "name");
  if (!name.ok()) return name.status();
  auto pose = PoseFromJson(j, "pose");
  if (!pose.ok()) return pose.status();
  return maps::DestinationRecord{0, 0, *name, *pose};
}

nav::Result<maps::ZoneRecord> ZoneFromJson(const nlohmann::json& j) {
  if (auto s = OnlyKeys(j, {"name", "kind", "speed_limit", "polygon"}); !s.ok()) return s;
  auto name = StringField(j, "name");
  if (!name.ok()) return name.status();
  auto kind = StringField(j, "kind");
  if (!kind.ok()) return kind.status();
  auto speed = NumberField(j, "speed_limit", 0.0);
  if (!speed.ok()) return speed.status();
  maps::ZoneRecord z{0, 0, *name, *kind, *speed, {}};
  const auto polygon = j.value("polygon", nlohmann::json());
  if (!polygon.is_array()) return BadRequest("polygon must be an array of [x, y]");
  for (const auto& p : polygon) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return BadRequest("polygon must be an array of [x, y]");
    }
    z.polygon.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return z;
}

nav::Result<maps::MapChanges> PlaceChangesFromJson(const nlohmann::json& body) {
  maps::MapChanges c;
  if (auto s = ReadRecords(body, "destinations", DestinationFromJson, &c.destinations); !s.ok()) {
    return s;
  }
  if (auto s = ReadRecords(body, "zones", ZoneFromJson, &c.zones); !s.ok()) return s;
  if (auto s = ReadIds(body, "delete_destinations", &c.deleted_destinations); !s.ok()) return s;
  if (auto s = ReadIds(body, "delete_zones", &c.deleted_zones); !s.ok()) return s;
  return c;
}

}  // namespace autochair::server::api
