// The OpenAPI 3 document, built from the route table so it always lists every route, with the
// request schemas written out here.
#include "server/api/api_server.h"
#include "server/api/ws_hub.h"

namespace autochair::server::api {
namespace {

nlohmann::json Obj(std::initializer_list<std::pair<const char*, nlohmann::json>> props,
                   std::vector<std::string> required = {}) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [k, v] : props) p[k] = v;
  nlohmann::json j = {{"type", "object"}, {"properties", p}};
  if (!required.empty()) j["required"] = required;
  return j;
}
const nlohmann::json kNumber = {{"type", "number"}};
const nlohmann::json kString = {{"type", "string"}};
const nlohmann::json kInteger = {{"type", "integer"}};
nlohmann::json Ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }
nlohmann::json ArrayOf(const nlohmann::json& item) { return {{"type", "array"}, {"items", item}}; }

nlohmann::json Schemas() {
  const nlohmann::json point = ArrayOf(kNumber);
  nlohmann::json s;
  s["Error"] = Obj({{"error", Obj({{"code", kString}, {"message", kString}}, {"code", "message"})}},
                   {"error"});
  s["Pose"] = Obj({{"x", kNumber}, {"y", kNumber}, {"yaw", kNumber}}, {"x", "y"});
  s["MapCreate"] = Obj({{"name", kString}}, {"name"});
  s["Map"] = Obj({{"id", kInteger}, {"name", kString}, {"versions", kInteger}});
  s["MapVersion"] = Obj({{"id", kInteger},
                         {"map", kInteger},
                         {"number", kInteger},
                         {"parent", kInteger},
                         {"source", {{"type", "string"}, {"enum", {"slam", "import", "edit"}}}},
                         {"width", kInteger},
                         {"height", kInteger},
                         {"resolution", kNumber},
                         {"origin", point}});
  s["MapImport"] =
      Obj({{"name", kString},
           {"yaml", {{"type", "string"}, {"description", "map_server YAML text"}}},
           {"image_base64", {{"type", "string"}, {"description", "the PGM or PNG image, base64"}}},
           {"note", kString}},
          {"name", "yaml", "image_base64"});
  const nlohmann::json value = {{"type", "string"}, {"enum", {"free", "occupied", "unknown"}}};
  s["Destination"] = Obj({{"name", kString}, {"pose", Ref("Pose")}}, {"name", "pose"});
  s["Zone"] = Obj({{"name", kString},
                   {"kind", {{"type", "string"}, {"enum", {"keep_out", "slow"}}}},
                   {"speed_limit", kNumber},
                   {"polygon", ArrayOf(point)}},
                  {"name", "kind", "polygon"});
  // Destination and zone changes saved with a version (with an id: replaces that record).
  const nlohmann::json with_id = Obj({{"id", kInteger}});
  const nlohmann::json place_changes = {
      {"destinations", ArrayOf({{"allOf", {Ref("Destination"), with_id}}})},
      {"zones", ArrayOf({{"allOf", {Ref("Zone"), with_id}}})},
      {"delete_destinations", ArrayOf(kInteger)},
      {"delete_zones", ArrayOf(kInteger)}};
  s["MapEdit"] = Obj(
      {{"parent", kInteger},
       {"note", kString},
       {"edits",
        ArrayOf(Obj(
            {{"shape", {{"type", "string"}, {"enum", {"cells", "line", "rectangle", "polygon"}}}},
             {"value", value},
             {"cells", ArrayOf(ArrayOf(kInteger))},
             {"from", point},
             {"to", point},
             {"width_m", kNumber},
             {"min", point},
             {"max", point},
             {"points", ArrayOf(point)}},
            {"shape", "value"}))}},
      {"parent", "edits"});
  for (const auto& [k, v] : place_changes.items()) s["MapEdit"]["properties"][k] = v;
  s["MapChanges"] = s["MapEdit"];
  s["MapChanges"].erase("required");
  s["MapChanges"]["description"] =
      "all or nothing; a new version only when edits are given (then parent is required)";
  s["MapChangesResult"] = Obj({{"version", Ref("MapVersion")},
                               {"destinations", ArrayOf(Ref("Destination"))},
                               {"zones", ArrayOf(Ref("Zone"))}});
  const nlohmann::json stop = Obj({{"destination", kString}, {"pose", Ref("Pose")}});
  s["GoalRequest"] =
      Obj({{"destination", kString}, {"pose", Ref("Pose")}, {"waypoints", ArrayOf(stop)}});
  s["Goal"] = Obj({{"id", kInteger}, {"state", kString}, {"spec", {{"type", "object"}}}});
  s["ModeRequest"] = Obj(
      {{"mode", {{"type", "string"}, {"enum", {"idle", "localization", "mapping"}}}}}, {"mode"});
  s["Teleop"] = Obj({{"linear", kNumber}, {"angular", kNumber}}, {"linear", "angular"});
  s["TokenRequest"] =
      Obj({{"name", kString},
           {"role", {{"type", "string"}, {"enum", {"operator", "rider", "viewer"}}}}},
          {"name", "role"});
  s["Account"] = Obj({{"id", kInteger}, {"name", kString}, {"role", kString}});
  s["Job"] = Obj({{"id", kInteger},
                  {"state", kString},
                  {"progress", kNumber},
                  {"stage", kString},
                  {"result", {{"type", "object"}}},
                  {"error", Ref("Error")}});
  s["JobAccepted"] = Obj({{"job", kInteger}, {"status_url", kString}});
  s["Status"] = Obj({{"mode", kString},
                     {"mission", kString},
                     {"pose", Ref("Pose")},
                     {"confidence", kNumber},
                     {"faults", ArrayOf(Obj({{"code", kString}, {"message", kString}}))}});
  s["Health"] = Obj({{"status", {{"type", "string"}, {"enum", {"pass", "warn", "fail"}}}},
                     {"checks", {{"type", "object"}}}});
  return s;
}

}  // namespace

nlohmann::json ApiServer::OpenApi() const {
  nlohmann::json paths = nlohmann::json::object();
  for (const Route& r : router_.routes()) {
    std::string method(http::to_string(r.method));
    for (auto& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    nlohmann::json op = {{"summary", r.summary}, {"tags", {r.tag}}};
    op["operationId"] = method + r.pattern;
    nlohmann::json params = nlohmann::json::array();
    for (std::size_t i = r.pattern.find('{'); i != std::string::npos;
         i = r.pattern.find('{', i + 1)) {
      const std::string name = r.pattern.substr(i + 1, r.pattern.find('}', i) - i - 1);
      params.push_back({{"name", name},
                        {"in", "path"},
                        {"required", true},
                        {"schema", name == "name" || name == "file" ? kString : kInteger}});
    }
    if (!params.empty()) op["parameters"] = params;
    if (!r.request_schema.empty()) {
      op["requestBody"] = {
          {"required", true},
          {"content", {{"application/json", {{"schema", Ref(r.request_schema)}}}}}};
    }
    nlohmann::json ok = {{"description", "success"}};
    if (!r.response_schema.empty()) {
      ok["content"] = {
          {r.response_schema == "Health" ? "application/health+json" : "application/json",
           {{"schema", Ref(r.response_schema)}}}};
    }
    const std::string code = r.method == http::verb::post ? "2XX" : "200";
    const nlohmann::json error = {{"description", "error"},
                                  {"content", {{"application/json", {{"schema", Ref("Error")}}}}}};
    op["responses"] = {{code, ok}, {"4XX", error}, {"5XX", error}};
    if (r.min_role) {
      op["security"] = {{{"bearer", nlohmann::json::array()}}};
      op["x-min-role"] = std::string(maps::ToString(*r.min_role));
    } else {
      op["security"] = nlohmann::json::array();
    }
    paths[r.pattern][method] = op;
  }
  nlohmann::json topics = WsTopics();
  paths["/api/v1/ws"]["get"] = {
      {"summary",
       "WebSocket (subprotocol autochair.v1): envelope {op, id, topic, msg}; server sends "
       "hello, clients subscribe/unsubscribe topics with msg.throttle_ms; map and "
       "local_costmap arrive as binary frames (4-byte length, JSON header, PNG); door: the "
       "detected door {left, right, width_m}; obstacles: people the tracker follows {x, y, vx, "
       "vy, radius} and the frame's obstacle points the map does not explain [[x, y], ...]; "
       "status and pose are sent from each tick's early sample, taken after localization and "
       "before perception and navigation, so status carries the navigation fields (mission, "
       "goal, gate, control, costmaps_stale) of the previous tick, what is in force at that "
       "moment, and loop.sample_ms (the tick's start to the sample, ms); the other topics are "
       "sent once the tick has finished"},
      {"tags", {"telemetry"}},
      {"operationId", "get/api/v1/ws"},
      {"x-topics", topics},
      {"security", {{{"bearer", nlohmann::json::array()}}}},
      {"responses", {{"101", {{"description", "switching protocols"}}}}}};
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "autochair API"},
            {"version", "1"},
            {"description", "The onboard server of a self-driving wheelchair."}}},
          {"paths", paths},
          {"components",
           {{"schemas", Schemas()},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace autochair::server::api
