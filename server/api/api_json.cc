#include "server/api/api_json.h"

#include "server/api/telemetry.h"

namespace autochair::server::api {
namespace {

template <typename T>
nlohmann::json Opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json ToJson(const maps::MapInfo& m) {
  return {{"id", m.id},
          {"name", m.name},
          {"created_utc", m.created_utc},
          {"created_by", m.created_by},
          {"versions", m.versions},
          {"latest_version", Opt(m.latest_id)}};
}

nlohmann::json ToJson(const maps::MapVersionInfo& v) {
  return {{"id", v.id},
          {"map", v.map_id},
          {"number", v.number},
          {"parent", Opt(v.parent_id)},
          {"source", v.source},
          {"author", v.author},
          {"note", v.note},
          {"width", v.width},
          {"height", v.height},
          {"resolution", v.resolution},
          {"origin", {v.origin.x(), v.origin.y()}},
          {"created_utc", v.created_utc},
          {"approved_utc", Opt(v.approved_utc)},
          {"approved_by", Opt(v.approved_by)},
          {"png_bytes", v.png_bytes}};
}

nlohmann::json ToJson(const maps::DestinationRecord& d) {
  return {{"id", d.id}, {"map", d.map_id}, {"name", d.name}, {"pose", PoseJson(d.pose)}};
}

nlohmann::json ToJson(const maps::ZoneRecord& z) {
  nlohmann::json polygon = nlohmann::json::array();
  for (const auto& p : z.polygon) polygon.push_back({p.x(), p.y()});
  return {{"id", z.id},
          {"map", z.map_id},
          {"name", z.name},
          {"kind", z.kind},
          {"speed_limit", z.speed_limit},
          {"polygon", polygon}};
}

nlohmann::json ToJson(const maps::GoalRecord& g) {
  return {{"id", g.id},
          {"created_utc", g.created_utc},
          {"author", g.author},
          {"spec", nlohmann::json::parse(g.spec, nullptr, false)},
          {"state", g.state},
          {"finished_utc", Opt(g.finished_utc)},
          {"failure_code", g.failure_code},
          {"failure_message", g.failure_message}};
}

nlohmann::json ToJson(const maps::AuditEntry& a) {
  return {{"id", a.id},
          {"time_utc", a.time_utc},
          {"actor", a.actor},
          {"action", a.action},
          {"detail", nlohmann::json::parse(a.detail, nullptr, false)}};
}

nlohmann::json ToJson(const maps::Account& a) {
  return {{"id", a.id},
          {"name", a.name},
          {"role", std::string(maps::ToString(a.role))},
          {"created_utc", a.created_utc},
          {"active_tokens", a.active_tokens}};
}

}  // namespace autochair::server::api
